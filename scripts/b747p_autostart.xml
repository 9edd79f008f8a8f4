<?xml version="1.0"?>
<runscript name="B747P autostart">
  <description>Cold and dark on the runway (reset00, parking brake set), autostart armed on all four
    engines and their fuel control switches at RUN: the crew only pulls each start switch in turn
    (3, 2, 1, 0); the EEC gives ignition and fuel at its N2, watches each start and cuts the
    starter out. Ends when all four are at idle.</description>
  <use aircraft="B747P" initialize="reset00"/>
  <run start="0.0" end="400.0" dt="0.008333333333333333">
    <event name="cold and dark, parking brake set, autostart armed, fuel control switches at RUN">
      <condition>simulation/sim-time-sec ge 0.0</condition>
      <set name="propulsion/engine[0]/set-running" value="0"/>
      <set name="propulsion/engine[1]/set-running" value="0"/>
      <set name="propulsion/engine[2]/set-running" value="0"/>
      <set name="propulsion/engine[3]/set-running" value="0"/>
      <set name="propulsion/engine[0]/cutoff-cmd" value="0"/>
      <set name="propulsion/engine[1]/cutoff-cmd" value="0"/>
      <set name="propulsion/engine[2]/cutoff-cmd" value="0"/>
      <set name="propulsion/engine[3]/cutoff-cmd" value="0"/>
      <set name="fcs/throttle-cmd-norm[0]" value="0"/>
      <set name="fcs/throttle-cmd-norm[1]" value="0"/>
      <set name="fcs/throttle-cmd-norm[2]" value="0"/>
      <set name="fcs/throttle-cmd-norm[3]" value="0"/>
      <set name="propulsion/engine[0]/autostart-cmd" value="1"/>
      <set name="propulsion/engine[1]/autostart-cmd" value="1"/>
      <set name="propulsion/engine[2]/autostart-cmd" value="1"/>
      <set name="propulsion/engine[3]/autostart-cmd" value="1"/>
      <set name="fcs/left-brake-cmd-norm" value="1"/>
      <set name="fcs/right-brake-cmd-norm" value="1"/>
    </event>
    <event name="engine 3: start switch">
      <condition>simulation/sim-time-sec ge 2.0</condition>
      <set name="propulsion/engine[3]/starter-cmd" value="1"/>
    </event>
    <event name="engine 3 at idle: start switch released; engine 2: start switch">
      <condition>propulsion/engine[3]/phase eq 4</condition>
      <set name="propulsion/engine[3]/starter-cmd" value="0"/>
      <set name="propulsion/engine[2]/starter-cmd" value="1"/>
    </event>
    <event name="engine 2 at idle: start switch released; engine 1: start switch">
      <condition>propulsion/engine[2]/phase eq 4</condition>
      <set name="propulsion/engine[2]/starter-cmd" value="0"/>
      <set name="propulsion/engine[1]/starter-cmd" value="1"/>
    </event>
    <event name="engine 1 at idle: start switch released; engine 0: start switch">
      <condition>propulsion/engine[1]/phase eq 4</condition>
      <set name="propulsion/engine[1]/starter-cmd" value="0"/>
      <set name="propulsion/engine[0]/starter-cmd" value="1"/>
    </event>
    <event name="engine 0 at idle: start switch released">
      <condition>propulsion/engine[0]/phase eq 4</condition>
      <set name="propulsion/engine[0]/starter-cmd" value="0"/>
    </event>
    <event name="all four at idle: done">
      <condition>propulsion/engine[0]/phase eq 4
        propulsion/engine[1]/phase eq 4
        propulsion/engine[2]/phase eq 4
        propulsion/engine[3]/phase eq 4</condition>
      <set name="simulation/terminate" value="1"/>
    </event>
  </run>
</runscript>
