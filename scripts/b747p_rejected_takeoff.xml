<?xml version="1.0"?>
<runscript name="B747P rejected take-off">
  <description>Take-off from reset00 with the four cf6-class engines running at take-off thrust,
    rejected at 120 kt: all four throttles to idle and maximum brakes at once (no reverse thrust),
    the aircraft brought to a stop on the runway (14 CFR Part 60 Appendix A 1.e.1).</description>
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
    <event name="abort">
      <condition>velocities/vc-kts ge 120</condition>
      <set name="fcs/throttle-cmd-norm[0]" value="0"/>
      <set name="fcs/throttle-cmd-norm[1]" value="0"/>
      <set name="fcs/throttle-cmd-norm[2]" value="0"/>
      <set name="fcs/throttle-cmd-norm[3]" value="0"/>
      <set name="fcs/left-brake-cmd-norm" value="1"/>
      <set name="fcs/right-brake-cmd-norm" value="1"/>
    </event>
  </run>
</runscript>
