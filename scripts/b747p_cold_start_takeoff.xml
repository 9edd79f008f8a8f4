<?xml version="1.0"?>
<runscript name="B747P cold-start take-off">
  <description>Cold and dark on the runway (reset00), parking brake set: the four cf6-class
    engines are started in sequence 3, 2, 1, 0 (starter and ignition, fuel at 20 % N2, short of
    maximum motoring at about 22 %; starter and ignition off once stabilised at idle), then
    take-off thrust, brakes off, rotation at 155 kt, gear up at 400 ft and an autopilot climb to
    5,000 ft at climb thrust (the lever's climb point, 0.8, from 800 ft; the autopilot's climb
    rate up to 3,600 ft/min: about 240 kt), thrust back at 4,800 ft to level off near 250 kt.
    The README's main job.</description>
  <use aircraft="B747P" initialize="reset00"/>
  <run start="0.0" end="420.0" dt="0.008333333333333333">
    <event name="cold and dark, parking brake set">
      <condition>simulation/sim-time-sec ge 0.0</condition>
      <set name="propulsion/engine[0]/set-running" value="0"/>
      <set name="propulsion/engine[0]/cutoff-cmd" value="1"/>
      <set name="fcs/throttle-cmd-norm[0]" value="0"/>
      <set name="propulsion/engine[1]/set-running" value="0"/>
      <set name="propulsion/engine[1]/cutoff-cmd" value="1"/>
      <set name="fcs/throttle-cmd-norm[1]" value="0"/>
      <set name="propulsion/engine[2]/set-running" value="0"/>
      <set name="propulsion/engine[2]/cutoff-cmd" value="1"/>
      <set name="fcs/throttle-cmd-norm[2]" value="0"/>
      <set name="propulsion/engine[3]/set-running" value="0"/>
      <set name="propulsion/engine[3]/cutoff-cmd" value="1"/>
      <set name="fcs/throttle-cmd-norm[3]" value="0"/>
      <set name="fcs/left-brake-cmd-norm" value="1"/>
      <set name="fcs/right-brake-cmd-norm" value="1"/>
    </event>
    <event name="engine 3: starter and ignition">
      <condition>simulation/sim-time-sec ge 2.0</condition>
      <set name="propulsion/engine[3]/starter-cmd" value="1"/>
      <set name="propulsion/engine[3]/ignition-cmd" value="1"/>
    </event>
    <event name="engine 3: fuel on at 20 % N2">
      <condition>propulsion/engine[3]/n2 ge 20</condition>
      <set name="propulsion/engine[3]/cutoff-cmd" value="0"/>
    </event>
    <event name="engine 3: stabilised, starter and ignition off">
      <condition>propulsion/engine[3]/phase eq 4</condition>
      <set name="propulsion/engine[3]/starter-cmd" value="0"/>
      <set name="propulsion/engine[3]/ignition-cmd" value="0"/>
    </event>
    <event name="engine 2: starter and ignition">
      <condition>propulsion/engine[3]/phase eq 4</condition>
      <set name="propulsion/engine[2]/starter-cmd" value="1"/>
      <set name="propulsion/engine[2]/ignition-cmd" value="1"/>
    </event>
    <event name="engine 2: fuel on at 20 % N2">
      <condition>propulsion/engine[2]/n2 ge 20</condition>
      <set name="propulsion/engine[2]/cutoff-cmd" value="0"/>
    </event>
    <event name="engine 2: stabilised, starter and ignition off">
      <condition>propulsion/engine[2]/phase eq 4</condition>
      <set name="propulsion/engine[2]/starter-cmd" value="0"/>
      <set name="propulsion/engine[2]/ignition-cmd" value="0"/>
    </event>
    <event name="engine 1: starter and ignition">
      <condition>propulsion/engine[2]/phase eq 4</condition>
      <set name="propulsion/engine[1]/starter-cmd" value="1"/>
      <set name="propulsion/engine[1]/ignition-cmd" value="1"/>
    </event>
    <event name="engine 1: fuel on at 20 % N2">
      <condition>propulsion/engine[1]/n2 ge 20</condition>
      <set name="propulsion/engine[1]/cutoff-cmd" value="0"/>
    </event>
    <event name="engine 1: stabilised, starter and ignition off">
      <condition>propulsion/engine[1]/phase eq 4</condition>
      <set name="propulsion/engine[1]/starter-cmd" value="0"/>
      <set name="propulsion/engine[1]/ignition-cmd" value="0"/>
    </event>
    <event name="engine 0: starter and ignition">
      <condition>propulsion/engine[1]/phase eq 4</condition>
      <set name="propulsion/engine[0]/starter-cmd" value="1"/>
      <set name="propulsion/engine[0]/ignition-cmd" value="1"/>
    </event>
    <event name="engine 0: fuel on at 20 % N2">
      <condition>propulsion/engine[0]/n2 ge 20</condition>
      <set name="propulsion/engine[0]/cutoff-cmd" value="0"/>
    </event>
    <event name="engine 0: stabilised, starter and ignition off">
      <condition>propulsion/engine[0]/phase eq 4</condition>
      <set name="propulsion/engine[0]/starter-cmd" value="0"/>
      <set name="propulsion/engine[0]/ignition-cmd" value="0"/>
    </event>
    <event name="all four at idle: take-off thrust, brakes off">
      <condition>
        propulsion/engine[0]/phase eq 4
        propulsion/engine[1]/phase eq 4
        propulsion/engine[2]/phase eq 4
        propulsion/engine[3]/phase eq 4
      </condition>
      <set name="fcs/throttle-cmd-norm[0]" value="1" action="FG_RAMP" tc="3"/>
      <set name="fcs/throttle-cmd-norm[1]" value="1" action="FG_RAMP" tc="3"/>
      <set name="fcs/throttle-cmd-norm[2]" value="1" action="FG_RAMP" tc="3"/>
      <set name="fcs/throttle-cmd-norm[3]" value="1" action="FG_RAMP" tc="3"/>
      <set name="fcs/left-brake-cmd-norm" value="0"/>
      <set name="fcs/right-brake-cmd-norm" value="0"/>
    </event>
    <event name="rotate at 160 kt">
      <condition>velocities/vc-kts ge 160</condition>
      <set name="fcs/elevator-cmd-norm" value="-1.0" action="FG_RAMP" tc="3"/>
    </event>
    <event name="lift-off: ease the pull">
      <condition>position/h-agl-ft ge 30</condition>
      <set name="fcs/elevator-cmd-norm" value="-0.45" action="FG_RAMP" tc="2"/>
    </event>
    <event name="airborne: gear up, climb to 5,000 ft on the autopilot">
      <condition>position/h-agl-ft ge 400</condition>
      <set name="gear/gear-cmd-norm" value="0"/>
      <set name="ap/altitude-setpoint-ft" value="5000"/>
      <set name="ap/vs-limit-fps" value="60"/>
      <set name="ap/altitude-hold" value="1"/>
      <set name="ap/heading-hold" value="1"/>
    </event>
    <event name="climb thrust at 800 ft">
      <condition>position/h-agl-ft ge 800</condition>
      <set name="fcs/throttle-cmd-norm[0]" value="0.8" action="FG_RAMP" tc="5"/>
      <set name="fcs/throttle-cmd-norm[1]" value="0.8" action="FG_RAMP" tc="5"/>
      <set name="fcs/throttle-cmd-norm[2]" value="0.8" action="FG_RAMP" tc="5"/>
      <set name="fcs/throttle-cmd-norm[3]" value="0.8" action="FG_RAMP" tc="5"/>
    </event>
    <event name="levelling off at 5,000 ft: thrust back for about 250 kt">
      <condition>position/h-sl-ft ge 4800</condition>
      <set name="fcs/throttle-cmd-norm[0]" value="0.5" action="FG_RAMP" tc="5"/>
      <set name="fcs/throttle-cmd-norm[1]" value="0.5" action="FG_RAMP" tc="5"/>
      <set name="fcs/throttle-cmd-norm[2]" value="0.5" action="FG_RAMP" tc="5"/>
      <set name="fcs/throttle-cmd-norm[3]" value="0.5" action="FG_RAMP" tc="5"/>
    </event>
  </run>
</runscript>
