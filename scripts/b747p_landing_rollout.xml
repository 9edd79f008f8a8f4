<?xml version="1.0"?>
<runscript name="B747P landing roll-out with reverse thrust">
  <description>Landing roll-out from touchdown speed (initial condition rollout-140kt: on the runway at
    140 kt, the four cf6-class engines at idle): medium braking, the four reversers deployed to
    maximum reverse 1 s after touchdown, reverse idle at 80 kt and stowed by 60 kt (the FCTM's
    practice), to a stop.</description>
  <use aircraft="B747P" initialize="rollout-140kt"/>
  <run start="0.0" end="90.0" dt="0.008333333333333333">
    <event name="on the runway at touchdown speed, engines at idle, brakes">
      <condition>simulation/sim-time-sec ge 0.0</condition>
      <set name="propulsion/engine[0]/set-running" value="1"/>
      <set name="propulsion/engine[1]/set-running" value="1"/>
      <set name="propulsion/engine[2]/set-running" value="1"/>
      <set name="propulsion/engine[3]/set-running" value="1"/>
      <set name="fcs/throttle-cmd-norm[0]" value="0"/>
      <set name="fcs/throttle-cmd-norm[1]" value="0"/>
      <set name="fcs/throttle-cmd-norm[2]" value="0"/>
      <set name="fcs/throttle-cmd-norm[3]" value="0"/>
      <set name="fcs/left-brake-cmd-norm" value="0.5"/>
      <set name="fcs/right-brake-cmd-norm" value="0.5"/>
    </event>
    <event name="reversers: deploy to maximum reverse">
      <condition>simulation/sim-time-sec ge 1.0</condition>
      <set name="fcs/reverser-cmd-norm[0]" value="1"/>
      <set name="fcs/reverser-cmd-norm[1]" value="1"/>
      <set name="fcs/reverser-cmd-norm[2]" value="1"/>
      <set name="fcs/reverser-cmd-norm[3]" value="1"/>
    </event>
    <event name="80 kt: reverse idle">
      <condition>velocities/vc-kts le 80
        simulation/sim-time-sec ge 3</condition>
      <set name="fcs/reverser-cmd-norm[0]" value="0.001"/>
      <set name="fcs/reverser-cmd-norm[1]" value="0.001"/>
      <set name="fcs/reverser-cmd-norm[2]" value="0.001"/>
      <set name="fcs/reverser-cmd-norm[3]" value="0.001"/>
    </event>
    <event name="60 kt: stow">
      <condition>velocities/vc-kts le 60
        simulation/sim-time-sec ge 3</condition>
      <set name="fcs/reverser-cmd-norm[0]" value="0"/>
      <set name="fcs/reverser-cmd-norm[1]" value="0"/>
      <set name="fcs/reverser-cmd-norm[2]" value="0"/>
      <set name="fcs/reverser-cmd-norm[3]" value="0"/>
    </event>
    <event name="stopped">
      <condition>velocities/vg-fps le 0.5
        simulation/sim-time-sec ge 3</condition>
      <set name="simulation/terminate" value="1"/>
    </event>
  </run>
</runscript>
