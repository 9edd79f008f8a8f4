<?xml version="1.0"?>
<!-- A simple autopilot for the B747P (the plug-in's aircraft): altitude hold on the elevator,
     heading hold through bank on the ailerons, and sideslip-zeroing rudder for an engine out.
     ap/altitude-hold and ap/heading-hold (0/1) engage them; the plug-in latches the altitude
     and heading at the moment of engagement into ap/altitude-setpoint-ft and
     ap/heading-setpoint-deg unless a script has set those. The altitude hold climbs or descends
     towards its setpoint at most ap/vs-limit-fps (default 25 ft/s, 1,500 ft/min); a climb at
     climb thrust needs more (a 747 climbs at 3,000-4,000 ft/min at 250 kt near sea level). -->
<system name="B747P autopilot">
  <property value="0">ap/altitude-hold</property>
  <property value="0">ap/heading-hold</property>
  <property value="0">ap/altitude-setpoint-ft</property>
  <property value="0">ap/heading-setpoint-deg</property>
  <property value="25">ap/vs-limit-fps</property>

  <channel name="altitude hold">
    <summer name="ap/altitude-error-ft">
      <input>ap/altitude-setpoint-ft</input>
      <input>-position/h-sl-ft</input>
    </summer>
    <pure_gain name="ap/vs-command-fps">
      <input>ap/altitude-error-ft</input>
      <gain>0.08</gain>
      <clipto><min>-ap/vs-limit-fps</min><max>ap/vs-limit-fps</max></clipto>
    </pure_gain>
    <summer name="ap/vs-error-fps">
      <input>ap/vs-command-fps</input>
      <input>-velocities/h-dot-fps</input>
    </summer>
    <pid name="ap/elevator-pid">
      <input>ap/vs-error-fps</input>
      <kp>-0.006</kp>
      <ki>-0.0012</ki>
      <kd>0.0</kd>
      <trigger>ap/altitude-hold-off</trigger>
    </pid>
    <pure_gain name="ap/pitch-damping">
      <input>velocities/q-rad_sec</input>
      <gain>1.5</gain>
    </pure_gain>
    <summer name="ap/elevator-sum">
      <input>ap/elevator-pid</input>
      <input>ap/pitch-damping</input>
      <clipto><min>-0.5</min><max>0.5</max></clipto>
    </summer>
    <switch name="ap/altitude-hold-off">
      <default value="1"/>
      <test value="0">ap/altitude-hold eq 1</test>
    </switch>
    <switch name="ap/elevator-command">
      <default value="fcs/elevator-cmd-norm"/>
      <test value="ap/elevator-sum">ap/altitude-hold eq 1</test>
      <output>fcs/elevator-cmd-norm</output>
    </switch>
  </channel>

  <channel name="heading hold">
    <summer name="ap/heading-error-raw-deg">
      <input>ap/heading-setpoint-deg</input>
      <input>-attitude/psi-deg</input>
    </summer>
    <summer name="ap/heading-error-m360">
      <input>ap/heading-error-raw-deg</input>
      <bias>-360</bias>
    </summer>
    <summer name="ap/heading-error-p360">
      <input>ap/heading-error-raw-deg</input>
      <bias>360</bias>
    </summer>
    <switch name="ap/heading-error-deg">
      <default value="ap/heading-error-raw-deg"/>
      <test value="ap/heading-error-m360">ap/heading-error-raw-deg gt 180</test>
      <test value="ap/heading-error-p360">ap/heading-error-raw-deg lt -180</test>
    </switch>
    <pure_gain name="ap/bank-command-deg">
      <input>ap/heading-error-deg</input>
      <gain>1.5</gain>
      <clipto><min>-20</min><max>20</max></clipto>
    </pure_gain>
    <summer name="ap/bank-error-deg">
      <input>ap/bank-command-deg</input>
      <input>-attitude/phi-deg</input>
    </summer>
    <pure_gain name="ap/roll-p">
      <input>ap/bank-error-deg</input>
      <gain>0.03</gain>
    </pure_gain>
    <pure_gain name="ap/roll-damping">
      <input>velocities/p-rad_sec</input>
      <gain>-0.8</gain>
    </pure_gain>
    <summer name="ap/aileron-sum">
      <input>ap/roll-p</input>
      <input>ap/roll-damping</input>
      <clipto><min>-0.6</min><max>0.6</max></clipto>
    </summer>
    <switch name="ap/heading-hold-off">
      <default value="1"/>
      <test value="0">ap/heading-hold eq 1</test>
    </switch>
    <pid name="ap/rudder-pid">
      <input>aero/beta-deg</input>
      <kp>-0.08</kp>
      <ki>-0.04</ki>
      <kd>0.0</kd>
      <trigger>ap/heading-hold-off</trigger>
      <clipto><min>-1</min><max>1</max></clipto>
    </pid>
    <switch name="ap/aileron-command">
      <default value="fcs/aileron-cmd-norm"/>
      <test value="ap/aileron-sum">ap/heading-hold eq 1</test>
      <output>fcs/aileron-cmd-norm</output>
    </switch>
    <switch name="ap/rudder-command">
      <default value="fcs/rudder-cmd-norm"/>
      <test value="ap/rudder-pid">ap/heading-hold eq 1</test>
      <output>fcs/rudder-cmd-norm</output>
    </switch>
  </channel>
</system>
