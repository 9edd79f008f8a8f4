<?xml version="1.0"?>
<runscript name="B747P compressor stall in climb, recovered at idle">
  <description>From climb-10k (10,000 ft, 250 kt), trimmed: at 5 s engine 1 is brought to climb
    thrust (lever 0.9); at 20 s its compressor stalls and locks in (compressor-stall, severity
    0.8: flow and pressure collapse, EGT climbs, the speeds hang). 4 s later the crew retards
    thrust lever 1 to idle: the stall clears; 15 s after that the lever goes back to 0.9 and the
    engine accelerates normally.</description>
  <use aircraft="B747P" initialize="climb-10k"/>
  <run start="0.0" end="70.0" dt="0.008333333333333333">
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
    <event name="engine 1 to climb thrust">
      <condition>simulation/sim-time-sec ge 5.0</condition>
      <set name="fcs/throttle-cmd-norm[1]" value="0.9"/>
    </event>
    <event name="engine 1 compressor stall">
      <condition>simulation/sim-time-sec ge 20.0</condition>
      <set name="propulsion/engine[1]/malfunction/compressor-stall" value="0.8"/>
    </event>
    <event name="stall recognised: thrust lever 1 idle">
      <condition>simulation/sim-time-sec ge 24.0</condition>
      <set name="fcs/throttle-cmd-norm[1]" value="0"/>
    </event>
    <event name="thrust lever 1 back to climb">
      <condition>simulation/sim-time-sec ge 39.0</condition>
      <set name="fcs/throttle-cmd-norm[1]" value="0.9"/>
    </event>
  </run>
</runscript>
