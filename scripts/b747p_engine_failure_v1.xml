<?xml version="1.0"?>
<runscript name="B747P engine failure at V1 (severe damage)">
  <description>Take-off from reset00 at take-off thrust; at V1 (140 kt) engine 0 (left outboard)
    suffers severe damage (malfunction severe-damage, severity 1: a blade-out): a large step in
    every component's health and both rotors' imbalance. The take-off is continued: right rudder
    1.5 s later, rotation at 165 kt, gear up at 400 ft; there the crew runs the Engine Severe
    Damage memory items on engine 0 (thrust lever idle, fuel control switch cutoff) and the
    autopilot climbs to 3,000 ft on the runway heading.</description>
  <use aircraft="B747P" initialize="reset00"/>
  <run start="0.0" end="70.0" dt="0.008333333333333333">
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
    <event name="V1: engine 0 severe damage">
      <condition>velocities/vc-kts ge 140</condition>
      <set name="propulsion/engine[0]/malfunction/severe-damage" value="1"/>
    </event>
    <event name="pilot: rudder against the yaw">
      <condition>velocities/vc-kts ge 140</condition>
      <delay>1.5</delay>
      <set name="fcs/rudder-cmd-norm" value="-0.6" action="FG_RAMP" tc="1"/>
    </event>
    <event name="rotate at 165 kt">
      <condition>velocities/vc-kts ge 165</condition>
      <set name="fcs/elevator-cmd-norm" value="-1.0" action="FG_RAMP" tc="3"/>
    </event>
    <event name="lift-off: ease the pull">
      <condition>position/h-agl-ft ge 30</condition>
      <set name="fcs/elevator-cmd-norm" value="-0.45" action="FG_RAMP" tc="2"/>
    </event>
    <event name="airborne: gear up, autopilot climb on the runway heading">
      <condition>position/h-agl-ft ge 400</condition>
      <set name="gear/gear-cmd-norm" value="0"/>
      <set name="ap/altitude-setpoint-ft" value="3000"/>
      <set name="ap/heading-setpoint-deg" value="150"/>
      <set name="ap/altitude-hold" value="1"/>
      <set name="ap/heading-hold" value="1"/>
    </event>
    <event name="400 ft: engine severe damage memory items on engine 0">
      <condition>position/h-agl-ft ge 400</condition>
      <set name="fcs/throttle-cmd-norm[0]" value="0"/>
      <set name="propulsion/engine[0]/cutoff-cmd" value="1"/>
    </event>
  </run>
</runscript>
