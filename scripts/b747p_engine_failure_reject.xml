<?xml version="1.0"?>
<runscript name="B747P engine failure before V1 (severe damage): rejected take-off">
  <description>Take-off from reset00 at take-off thrust; at 100 kt, before V1, engine 3 (right
    outboard) suffers severe damage (severe-damage, severity 1). The crew rejects 1.5 s later
    (recognition): all thrust levers to idle, full brakes, left rudder, maximum reverse on the
    three good engines; engine 3's fuel control switch to cutoff. Reversers stowed below
    60 kt.</description>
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
    <event name="100 kt: engine 3 severe damage">
      <condition>velocities/vc-kts ge 100</condition>
      <set name="propulsion/engine[3]/malfunction/severe-damage" value="1"/>
    </event>
    <event name="reject: idle, brakes, rudder, engine 3 cut off">
      <condition>propulsion/engine[3]/malfunction/severe-damage ge 0.5</condition>
      <delay>1.5</delay>
      <set name="fcs/throttle-cmd-norm[0]" value="0"/>
      <set name="fcs/throttle-cmd-norm[1]" value="0"/>
      <set name="fcs/throttle-cmd-norm[2]" value="0"/>
      <set name="fcs/throttle-cmd-norm[3]" value="0"/>
      <set name="propulsion/engine[3]/cutoff-cmd" value="1"/>
      <set name="fcs/left-brake-cmd-norm" value="1"/>
      <set name="fcs/right-brake-cmd-norm" value="1"/>
      <set name="fcs/rudder-cmd-norm" value="0.3" action="FG_RAMP" tc="1"/>
    </event>
    <event name="reverse on engines 0-2">
      <condition>fcs/left-brake-cmd-norm ge 0.5</condition>
      <delay>0.5</delay>
      <set name="fcs/reverser-cmd-norm[0]" value="1"/>
      <set name="fcs/reverser-cmd-norm[1]" value="1"/>
      <set name="fcs/reverser-cmd-norm[2]" value="1"/>
    </event>
    <event name="60 kt: reversers stowed">
      <condition>
        velocities/vc-kts le 60
        fcs/left-brake-cmd-norm ge 0.5
      </condition>
      <set name="fcs/reverser-cmd-norm[0]" value="0"/>
      <set name="fcs/reverser-cmd-norm[1]" value="0"/>
      <set name="fcs/reverser-cmd-norm[2]" value="0"/>
    </event>
  </run>
</runscript>
