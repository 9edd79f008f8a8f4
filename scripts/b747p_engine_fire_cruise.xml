<?xml version="1.0"?>
<runscript name="B747P engine fire in flight, handle and bottles">
  <description>From climb-10k (10,000 ft, 250 kt), trimmed, altitude and heading hold: at 10 s a
    nacelle fire on engine 1 (engine-fire, severity 1: it needs both bottles). The crew, 3 s
    after FIRE ENG: thrust lever 1 to idle; 2 s later the fire handle pulled (fuel and bleed off)
    and the first bottle discharged; FIRE ENG still on 30 s after the first bottle: the second
    bottle.</description>
  <use aircraft="B747P" initialize="climb-10k"/>
  <run start="0.0" end="90.0" dt="0.008333333333333333">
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
    <event name="engine 1 nacelle fire">
      <condition>simulation/sim-time-sec ge 10.0</condition>
      <set name="propulsion/engine[1]/malfunction/engine-fire" value="1"/>
    </event>
    <event name="FIRE ENG 1: thrust lever idle">
      <condition>propulsion/engine[1]/alert/fire ge 0.5</condition>
      <delay>3</delay>
      <set name="fcs/throttle-cmd-norm[1]" value="0"/>
    </event>
    <event name="fire handle pulled, first bottle">
      <condition>propulsion/engine[1]/alert/fire ge 0.5</condition>
      <delay>5</delay>
      <set name="propulsion/engine[1]/fire-handle-cmd" value="1"/>
      <set name="propulsion/engine[1]/fire-bottle-cmd" value="1"/>
    </event>
    <event name="still burning 30 s later: second bottle">
      <condition>
        propulsion/engine[1]/fire-bottle-cmd ge 0.5
        propulsion/engine[1]/alert/fire ge 0.5
      </condition>
      <delay>30</delay>
      <set name="propulsion/engine[1]/fire-bottle-cmd" value="2"/>
    </event>
  </run>
</runscript>
