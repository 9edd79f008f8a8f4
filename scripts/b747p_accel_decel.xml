<?xml version="1.0"?>
<runscript name="B747P slam acceleration and deceleration">
  <description>14 CFR Part 60 Appendix A tests 1.f.1 and 1.f.2 on the ground, brakes set: four
    cf6-class engines running at idle, throttles slammed to take-off at 5 s and back to idle at
    25 s. `fly` prints Ti and Tt of thrust and N1 for every engine.</description>
  <use aircraft="B747P" initialize="reset00"/>
  <run start="0.0" end="45.0" dt="0.008333333333333333">
    <event name="engines running at idle, brakes set">
      <condition>simulation/sim-time-sec ge 0.0</condition>
      <set name="propulsion/engine[0]/set-running" value="1"/>
      <set name="propulsion/engine[1]/set-running" value="1"/>
      <set name="propulsion/engine[2]/set-running" value="1"/>
      <set name="propulsion/engine[3]/set-running" value="1"/>
      <set name="fcs/left-brake-cmd-norm" value="1"/>
      <set name="fcs/right-brake-cmd-norm" value="1"/>
    </event>
    <event name="slam to take-off">
      <condition>simulation/sim-time-sec ge 5.0</condition>
      <set name="fcs/throttle-cmd-norm[0]" value="1"/>
      <set name="fcs/throttle-cmd-norm[1]" value="1"/>
      <set name="fcs/throttle-cmd-norm[2]" value="1"/>
      <set name="fcs/throttle-cmd-norm[3]" value="1"/>
      <notify/>
    </event>
    <event name="slam to idle">
      <condition>simulation/sim-time-sec ge 25.0</condition>
      <set name="fcs/throttle-cmd-norm[0]" value="0"/>
      <set name="fcs/throttle-cmd-norm[1]" value="0"/>
      <set name="fcs/throttle-cmd-norm[2]" value="0"/>
      <set name="fcs/throttle-cmd-norm[3]" value="0"/>
      <notify/>
    </event>
  </run>
</runscript>
