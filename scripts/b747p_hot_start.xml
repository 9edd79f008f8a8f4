<?xml version="1.0"?>
<runscript name="B747P hot start on the ground, aborted">
  <description>At rest on the runway (reset00), APU bleed: engines 0-2 running at idle, engine 3
    started by hand with a hot start (hot-start, severity 1: the start fuel schedule too rich).
    Starter and ignition at 1 s, fuel at 12 s (N2 past the fuel-on speed); the EGT rises fast
    past the start limit (750 C); the crew aborts when the indicated EGT reaches the limit (fuel
    control switch cutoff, ignition off) and keeps motoring 30 s to purge it, then the starter
    off.</description>
  <use aircraft="B747P" initialize="reset00"/>
  <run start="0.0" end="80.0" dt="0.008333333333333333">
    <event name="engines 0-2 running at idle, brakes on, engine 3 at rest">
      <condition>simulation/sim-time-sec ge 0.0</condition>
      <set name="propulsion/engine[0]/set-running" value="1"/>
      <set name="propulsion/engine[1]/set-running" value="1"/>
      <set name="propulsion/engine[2]/set-running" value="1"/>
      <set name="propulsion/engine[3]/set-running" value="0"/>
      <set name="fcs/left-brake-cmd-norm" value="1"/>
      <set name="fcs/right-brake-cmd-norm" value="1"/>
      <set name="propulsion/engine[3]/malfunction/hot-start" value="1"/>
    </event>
    <event name="engine 3: starter and ignition">
      <condition>simulation/sim-time-sec ge 1.0</condition>
      <set name="propulsion/engine[3]/starter-cmd" value="1"/>
      <set name="propulsion/engine[3]/ignition-cmd" value="1"/>
    </event>
    <event name="engine 3: fuel on">
      <condition>simulation/sim-time-sec ge 12.0</condition>
      <set name="propulsion/engine[3]/cutoff-cmd" value="0"/>
    </event>
    <event name="EGT at the start limit: abort, keep motoring">
      <condition>
        propulsion/engine[3]/indicated/egt-degC ge 750
        simulation/sim-time-sec ge 12.0
      </condition>
      <set name="propulsion/engine[3]/cutoff-cmd" value="1"/>
      <set name="propulsion/engine[3]/ignition-cmd" value="0"/>
    </event>
    <event name="motored 30 s: starter off">
      <condition>
        propulsion/engine[3]/cutoff-cmd ge 0.5
        simulation/sim-time-sec ge 13.0
      </condition>
      <delay>30</delay>
      <set name="propulsion/engine[3]/starter-cmd" value="0"/>
    </event>
  </run>
</runscript>
