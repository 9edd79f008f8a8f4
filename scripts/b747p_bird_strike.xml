<?xml version="1.0"?>
<runscript name="B747P bird strike on take-off">
  <description>Take-off from reset00 at take-off thrust; at rotation (165 kt) engine 1 (left
    inboard) ingests a bird: fan damage (fan-damage, severity 0.6: fan efficiency and flow down,
    the fan out of balance) and a surge that recovers by itself (compressor-stall, severity 0.3).
    The crew continues the take-off with the engine running (it recovers, vibrating), gear up at
    400 ft, autopilot climb to 3,000 ft.</description>
  <use aircraft="B747P" initialize="reset00"/>
  <run start="0.0" end="60.0" dt="0.008333333333333333">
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
    <event name="rotation: bird ingested by engine 1">
      <condition>velocities/vc-kts ge 165</condition>
      <set name="propulsion/engine[1]/malfunction/fan-damage" value="0.6"/>
      <set name="propulsion/engine[1]/malfunction/compressor-stall" value="0.3"/>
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
  </run>
</runscript>
