<?xml version="1.0"?>
<runscript name="B747P in-flight shutdown and relight">
  <description>From climb-10k (10,000 ft, 250 kt), trimmed for level flight, altitude and heading
    hold engaged: engine 2 is shut down at 10 s (fuel cut off) and windmills; at 70 s fuel and
    ignition are given back with the starter assisting (at 250 kt and 10,000 ft the windmill
    alone turns the core too slowly to light: the starter-assisted relight of the envelope), the
    engine relights and reaches idle; its throttle lever never moved, so its EEC then takes it
    back to the thrust it had.</description>
  <use aircraft="B747P" initialize="climb-10k"/>
  <run start="0.0" end="180.0" dt="0.008333333333333333">
    <event name="run, trimmed">
      <condition>simulation/sim-time-sec ge 0.0</condition>
      <set name="propulsion/engine[0]/set-running" value="1"/>
      <set name="propulsion/engine[1]/set-running" value="1"/>
      <set name="propulsion/engine[2]/set-running" value="1"/>
      <set name="propulsion/engine[3]/set-running" value="1"/>
      <set name="simulation/plugin-trim" value="1"/>
    </event>
    <event name="autopilot on">
      <condition>simulation/sim-time-sec ge 1.0</condition>
      <set name="ap/altitude-hold" value="1"/>
      <set name="ap/heading-hold" value="1"/>
    </event>
    <event name="engine 2 shut down">
      <condition>simulation/sim-time-sec ge 10.0</condition>
      <set name="propulsion/engine[2]/cutoff-cmd" value="1"/>
    </event>
    <event name="engine 2 relight: fuel, ignition, starter">
      <condition>simulation/sim-time-sec ge 70.0</condition>
      <set name="propulsion/engine[2]/cutoff-cmd" value="0"/>
      <set name="propulsion/engine[2]/ignition-cmd" value="1"/>
      <set name="propulsion/engine[2]/starter-cmd" value="1"/>
    </event>
    <event name="engine 2 back at idle: starter and ignition off">
      <condition>
        simulation/sim-time-sec ge 71.0
        propulsion/engine[2]/phase eq 4
      </condition>
      <set name="propulsion/engine[2]/starter-cmd" value="0"/>
      <set name="propulsion/engine[2]/ignition-cmd" value="0"/>
    </event>
  </run>
</runscript>
