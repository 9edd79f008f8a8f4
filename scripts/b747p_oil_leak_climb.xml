<?xml version="1.0"?>
<runscript name="B747P oil leak in climb, precautionary shutdown">
  <description>From climb-10k (10,000 ft, 250 kt), trimmed, altitude and heading hold: at 10 s
    engine 2 starts losing oil (oil-leak, severity 1: the tank empties within 5 minutes). The
    quantity falls; once the pump draws air the pressure falls and OIL PRESSURE LOW shows. 5 s
    after the alert the crew retards thrust lever 2 to idle and, 10 s later, shuts the engine
    down (fuel control switch cutoff): a precautionary shutdown before the bearings
    distress. Flown at 60 Hz (the five minutes the tank takes to empty).</description>
  <use aircraft="B747P" initialize="climb-10k"/>
  <run start="0.0" end="340.0" dt="0.016666666666666666">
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
    <event name="engine 2 oil leak">
      <condition>simulation/sim-time-sec ge 10.0</condition>
      <set name="propulsion/engine[2]/malfunction/oil-leak" value="1"/>
    </event>
    <event name="OIL PRESSURE LOW 2: thrust lever idle">
      <condition>propulsion/engine[2]/alert/oil-pressure-low ge 0.5</condition>
      <delay>5</delay>
      <set name="fcs/throttle-cmd-norm[2]" value="0"/>
    </event>
    <event name="precautionary shutdown of engine 2">
      <condition>propulsion/engine[2]/alert/oil-pressure-low ge 0.5</condition>
      <delay>15</delay>
      <set name="propulsion/engine[2]/cutoff-cmd" value="1"/>
    </event>
  </run>
</runscript>
