<?xml version="1.0"?>
<runscript name="B747P cross-bleed start">
  <description>APU bleed off, engine 3 running, engines 0-2 cold (reset00, parking brake set): engine 2 is
    started from engine 3's bleed air through the duct. The crew advances the donor's throttle
    first (a donor at idle gives a weak, slow start), starter and ignition, fuel at 20 % N2,
    starter off at idle, donor back to idle.</description>
  <use aircraft="B747P" initialize="reset00"/>
  <run start="0.0" end="120.0" dt="0.008333333333333333">
    <event name="engine 3 running at idle, the others cold; APU bleed off">
      <condition>simulation/sim-time-sec ge 0.0</condition>
      <set name="propulsion/engine[3]/set-running" value="1"/>
      <set name="pneumatic/apu-bleed-cmd" value="0"/>
      <set name="propulsion/engine[0]/set-running" value="0"/>
      <set name="propulsion/engine[1]/set-running" value="0"/>
      <set name="propulsion/engine[2]/set-running" value="0"/>
      <set name="propulsion/engine[0]/cutoff-cmd" value="1"/>
      <set name="propulsion/engine[1]/cutoff-cmd" value="1"/>
      <set name="propulsion/engine[2]/cutoff-cmd" value="1"/>
      <set name="fcs/throttle-cmd-norm[0]" value="0"/>
      <set name="fcs/throttle-cmd-norm[1]" value="0"/>
      <set name="fcs/throttle-cmd-norm[2]" value="0"/>
      <set name="fcs/throttle-cmd-norm[3]" value="0"/>
      <set name="fcs/left-brake-cmd-norm" value="1"/>
      <set name="fcs/right-brake-cmd-norm" value="1"/>
    </event>
    <event name="donor: engine 3 throttle advanced for the cross-bleed start">
      <condition>simulation/sim-time-sec ge 1.0</condition>
      <set name="fcs/throttle-cmd-norm[3]" value="0.45"/>
    </event>
    <event name="engine 2: starter and ignition">
      <condition>simulation/sim-time-sec ge 8.0</condition>
      <set name="propulsion/engine[2]/starter-cmd" value="1"/>
      <set name="propulsion/engine[2]/ignition-cmd" value="1"/>
    </event>
    <event name="engine 2: fuel on at 20 % N2">
      <condition>propulsion/engine[2]/n2 ge 20</condition>
      <set name="propulsion/engine[2]/cutoff-cmd" value="0"/>
    </event>
    <event name="engine 2: stabilised, starter and ignition off, donor back to idle">
      <condition>propulsion/engine[2]/phase eq 4</condition>
      <set name="propulsion/engine[2]/starter-cmd" value="0"/>
      <set name="propulsion/engine[2]/ignition-cmd" value="0"/>
      <set name="fcs/throttle-cmd-norm[3]" value="0"/>
    </event>
  </run>
</runscript>
