<?xml version="1.0"?>
<runscript name="B747P fuel starvation, refuel and relight">
  <description>From climb-10k (10,000 ft, 250 kt), trimmed, altitude and heading hold engaged:
    at 10 s engine 2's feed tank is left with 30 lb (a crossfeed mistake); the engine burns them,
    flames out when the tank is dry and windmills, its fuel lever still open. At 60 s the tank is
    refilled (the crossfeed corrected): fuel reaches the engine again. At 70 s ignition and
    starter are selected; the engine relights and reaches idle, and its EEC takes it back to the
    thrust its lever asks for.</description>
  <use aircraft="B747P" initialize="climb-10k"/>
  <run start="0.0" end="150.0" dt="0.008333333333333333">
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
    <event name="engine 2 feed tank nearly empty">
      <condition>simulation/sim-time-sec ge 10.0</condition>
      <set name="propulsion/tank[2]/contents-lbs" value="30"/>
    </event>
    <event name="engine 2 feed tank refilled">
      <condition>simulation/sim-time-sec ge 60.0</condition>
      <set name="propulsion/tank[2]/contents-lbs" value="20000"/>
    </event>
    <event name="engine 2 relight: ignition and starter">
      <condition>simulation/sim-time-sec ge 70.0</condition>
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
