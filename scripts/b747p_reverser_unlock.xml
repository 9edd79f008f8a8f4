<?xml version="1.0"?>
<runscript name="B747P thrust reverser unlocked in flight">
  <description>From climb-10k (10,000 ft, 250 kt), trimmed, altitude hold only (no heading hold,
    so that the yaw shows): at 10 s engine 3's (right outboard) reverser unlocks without command
    (reverser-uncommanded-deploy, severity 1). The air loads move its sleeve out; the EEC holds
    that engine at idle as certification requires and the autostow tries to stow it; the
    aircraft yaws to the right, toward the engine. No crew action for 20 s.</description>
  <use aircraft="B747P" initialize="climb-10k"/>
  <run start="0.0" end="30.0" dt="0.008333333333333333">
    <event name="run, trimmed">
      <condition>simulation/sim-time-sec ge 0.0</condition>
      <set name="propulsion/engine[0]/set-running" value="1"/>
      <set name="propulsion/engine[1]/set-running" value="1"/>
      <set name="propulsion/engine[2]/set-running" value="1"/>
      <set name="propulsion/engine[3]/set-running" value="1"/>
      <set name="simulation/plugin-trim" value="1"/>
    </event>
    <event name="altitude hold on">
      <condition>simulation/sim-time-sec ge 1.0</condition>
      <set name="ap/altitude-hold" value="1"/>
    </event>
    <event name="engine 3 reverser unlocked">
      <condition>simulation/sim-time-sec ge 10.0</condition>
      <set name="propulsion/engine[3]/malfunction/reverser-uncommanded-deploy" value="1"/>
    </event>
  </run>
</runscript>
