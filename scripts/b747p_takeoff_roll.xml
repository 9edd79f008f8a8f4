<?xml version="1.0"?>
<runscript name="B747P take-off roll">
  <description>Four cf6-class engines set running at take-off throttle on the runway, brakes off:
    the first 30 s of the take-off roll.</description>
  <use aircraft="B747P" initialize="reset00"/>
  <run start="0.0" end="30.0" dt="0.008333333333333333">
    <event name="engines running at take-off throttle">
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
  </run>
</runscript>
