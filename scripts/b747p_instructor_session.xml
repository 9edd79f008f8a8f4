<?xml version="1.0"?>
<runscript name="B747P at 10,000 ft for an instructor session">
  <description>From climb-10k (10,000 ft, 250 kt), trimmed, altitude and heading hold, the four
    engines running: nothing scripted happens. Fly it with the instructor station open
    (python -m plugin fly scripts/b747p_instructor_session.xml --instructor --realtime) and
    inject, clear and freeze from python -m plugin instructor or MAVProxy (README "The instructor
    station").</description>
  <use aircraft="B747P" initialize="climb-10k"/>
  <run start="0.0" end="600.0" dt="0.008333333333333333">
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
  </run>
</runscript>
