<?xml version="1.0"?>
<runscript name="B747P engine-out autopilot hold">
  <description>From climb-10k, trimmed, altitude and heading hold engaged at 1 s, engine 0 shut
    down at 5 s (fuel cut off; it windmills): five minutes hands-off.</description>
  <use aircraft="B747P" initialize="climb-10k"/>
  <run start="0.0" end="300.0" dt="0.008333333333333333">
    <event name="run">
      <condition>simulation/sim-time-sec ge 0.0</condition>
      <set name="propulsion/engine[0]/set-running" value="1"/>
      <set name="propulsion/engine[1]/set-running" value="1"/>
      <set name="propulsion/engine[2]/set-running" value="1"/>
      <set name="propulsion/engine[3]/set-running" value="1"/>
      <set name="simulation/plugin-trim" value="1"/>
    </event>
    <event name="ap on">
      <condition>simulation/sim-time-sec ge 1.0</condition>
      <set name="ap/altitude-hold" value="1"/>
      <set name="ap/heading-hold" value="1"/>
    </event>
    <event name="engine 0 shut down">
      <condition>simulation/sim-time-sec ge 5.0</condition>
      <set name="propulsion/engine[0]/cutoff-cmd" value="1"/>
    </event>
  </run>
</runscript>
