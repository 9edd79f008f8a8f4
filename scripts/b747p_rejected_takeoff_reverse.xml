<?xml version="1.0"?>
<runscript name="B747P rejected take-off with reverse thrust">
  <description>Take-off from reset00 with the four cf6-class engines at take-off thrust, rejected at
    120 kt: throttles to idle, maximum brakes and the four reversers deployed to maximum reverse at
    once (the reverse power comes once the sleeves are nearly deployed), reverse idle at 60 kt,
    stowed at 20 kt, stopped (14 CFR Part 60 Appendix A 1.e.2). b747p_rejected_takeoff.xml is the
    same abort without reverse.</description>
  <use aircraft="B747P" initialize="reset00"/>
  <run start="0.0" end="90.0" dt="0.008333333333333333">
    <event name="engines running at take-off thrust, brakes off">
      <condition>simulation/sim-time-sec ge 0.0</condition>
      <set name="propulsion/engine[0]/set-running" value="1"/>
      <set name="propulsion/engine[1]/set-running" value="1"/>
      <set name="propulsion/engine[2]/set-running" value="1"/>
      <set name="propulsion/engine[3]/set-running" value="1"/>
      <set name="fcs/throttle-cmd-norm[0]" value="1"/>
      <set name="fcs/throttle-cmd-norm[1]" value="1"/>
      <set name="fcs/throttle-cmd-norm[2]" value="1"/>
      <set name="fcs/throttle-cmd-norm[3]" value="1"/>
    </event>
    <event name="abort: idle, maximum brakes, reversers deployed to maximum reverse">
      <condition>velocities/vc-kts ge 120</condition>
      <set name="fcs/throttle-cmd-norm[0]" value="0"/>
      <set name="fcs/throttle-cmd-norm[1]" value="0"/>
      <set name="fcs/throttle-cmd-norm[2]" value="0"/>
      <set name="fcs/throttle-cmd-norm[3]" value="0"/>
      <set name="fcs/left-brake-cmd-norm" value="1"/>
      <set name="fcs/right-brake-cmd-norm" value="1"/>
      <set name="fcs/reverser-cmd-norm[0]" value="1"/>
      <set name="fcs/reverser-cmd-norm[1]" value="1"/>
      <set name="fcs/reverser-cmd-norm[2]" value="1"/>
      <set name="fcs/reverser-cmd-norm[3]" value="1"/>
    </event>
    <event name="60 kt: reverse idle">
      <condition>velocities/vc-kts le 60
        simulation/sim-time-sec ge 20</condition>
      <set name="fcs/reverser-cmd-norm[0]" value="0.001"/>
      <set name="fcs/reverser-cmd-norm[1]" value="0.001"/>
      <set name="fcs/reverser-cmd-norm[2]" value="0.001"/>
      <set name="fcs/reverser-cmd-norm[3]" value="0.001"/>
    </event>
    <event name="20 kt: reversers stowed">
      <condition>velocities/vg-fps le 34
        simulation/sim-time-sec ge 20</condition>
      <set name="fcs/reverser-cmd-norm[0]" value="0"/>
      <set name="fcs/reverser-cmd-norm[1]" value="0"/>
      <set name="fcs/reverser-cmd-norm[2]" value="0"/>
      <set name="fcs/reverser-cmd-norm[3]" value="0"/>
    </event>
    <event name="stopped">
      <condition>velocities/vg-fps le 0.5
        simulation/sim-time-sec ge 20</condition>
      <set name="simulation/terminate" value="1"/>
    </event>
  </run>
</runscript>
