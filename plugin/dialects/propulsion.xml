<?xml version="1.0"?>
<!-- The propulsion plug-in's MAVLink dialect: the instructor station's malfunction command, the
     malfunction catalogue and the engines' cockpit indications (plugin/instructor.py, README
     "The instructor station"). It extends common.xml; the ids (command 31050, messages
     44000-44001) were checked free in every XML pymavlink 2.4.50 ships
     (../shared/reference/mavlink.md, and tests/test_instructor_dialect.py checks again against the
     pymavlink installed). Turned into Python by pymavlink's own generator at first use, cached
     outside the source tree; the generated module is never committed. -->
<mavlink>
  <include>common.xml</include>
  <version>3</version>
  <dialect>31</dialect>
  <enums>
    <enum name="MAV_CMD">
      <entry value="31050" name="MAV_CMD_ENGINE_MALFUNCTION" hasLocation="false" isDestination="false">
        <description>Insert or clear a malfunction of the propulsion plug-in's catalogue (engines/malfunctions.toml; ENGINE_MALFUNCTION_INFO describes each entry). Refused (MAV_RESULT_DENIED, the reason in result_param2 as ENGINE_MALFUNCTION_DENIED) with nothing applied when a parameter is out of range.</description>
        <param index="1" label="Engine" minValue="0" maxValue="4" increment="1">Engine 1..4 (0: every engine).</param>
        <param index="2" label="Index" minValue="0" increment="1">Catalogue index (the entry's position in engines/malfunctions.toml, from 0). Ignored when the action is ENGINE_MALFUNCTION_ACTION_CLEAR_ALL.</param>
        <param index="3" label="Action" enum="ENGINE_MALFUNCTION_ACTION">Insert, clear this entry, or clear every entry of the engine.</param>
        <param index="4" label="Value" minValue="0">Insert: severity 0..1 for a severity entry, MAVLink FAILURE_TYPE mode 1..7 for a sensor entry, 1 or 2 detector loops for fire-loop-fault (0 clears).</param>
        <param index="5" label="Onset" units="s" minValue="0">Onset delay after the command.</param>
        <param index="6" label="Ramp" units="s" minValue="0">Time over which the severity ramps from 0 to its value.</param>
        <param index="7" reserved="true" default="0"/>
      </entry>
    </enum>
    <enum name="ENGINE_MALFUNCTION_ACTION">
      <description>What MAV_CMD_ENGINE_MALFUNCTION does.</description>
      <entry value="0" name="ENGINE_MALFUNCTION_ACTION_CLEAR"><description>Clear this entry on the engine(s).</description></entry>
      <entry value="1" name="ENGINE_MALFUNCTION_ACTION_INSERT"><description>Insert this entry (or change its value).</description></entry>
      <entry value="2" name="ENGINE_MALFUNCTION_ACTION_CLEAR_ALL"><description>Clear every entry of the engine(s).</description></entry>
    </enum>
    <enum name="ENGINE_MALFUNCTION_KIND">
      <description>What the value of a catalogue entry means.</description>
      <entry value="0" name="ENGINE_MALFUNCTION_KIND_SEVERITY"><description>Severity 0..1 (0 clears).</description></entry>
      <entry value="1" name="ENGINE_MALFUNCTION_KIND_SENSOR"><description>A sensor: MAVLink FAILURE_TYPE mode 1 off, 2 stuck, 3 garbage, 4 wrong, 5 slow, 6 delayed, 7 intermittent (0 clears).</description></entry>
      <entry value="2" name="ENGINE_MALFUNCTION_KIND_LOOPS"><description>Fire-detector loops faulted: 1 or 2 (0 clears).</description></entry>
    </enum>
    <enum name="ENGINE_MALFUNCTION_DENIED">
      <description>Why a command was refused (MAV_RESULT_DENIED): COMMAND_ACK.result_param2. A STATUSTEXT to the sender says it in words.</description>
      <entry value="1" name="ENGINE_MALFUNCTION_DENIED_ENGINE"><description>The engine (instance) is not one of this aircraft's.</description></entry>
      <entry value="2" name="ENGINE_MALFUNCTION_DENIED_INDEX"><description>The catalogue index is not an entry of the catalogue.</description></entry>
      <entry value="3" name="ENGINE_MALFUNCTION_DENIED_ACTION"><description>The action is not an ENGINE_MALFUNCTION_ACTION.</description></entry>
      <entry value="4" name="ENGINE_MALFUNCTION_DENIED_VALUE"><description>The value is out of the entry's range (or not a number).</description></entry>
      <entry value="5" name="ENGINE_MALFUNCTION_DENIED_TIMING"><description>The onset delay or ramp time is out of 0..86400 s (or not a number).</description></entry>
      <entry value="6" name="ENGINE_MALFUNCTION_DENIED_NOT_AVAILABLE"><description>The entry is not available on this engine's type.</description></entry>
      <entry value="7" name="ENGINE_MALFUNCTION_DENIED_PARAM"><description>Another parameter is out of range or not a number.</description></entry>
    </enum>
    <enum name="ENGINE_ALERT" bitmask="true">
      <description>Cockpit alerts of one engine (the ICD's propulsion/engine[i]/alert/ set).</description>
      <entry value="1" name="ENGINE_ALERT_ENG_FAIL"><description>ENG FAIL.</description></entry>
      <entry value="2" name="ENGINE_ALERT_OIL_PRESSURE_LOW"><description>Oil pressure low.</description></entry>
      <entry value="4" name="ENGINE_ALERT_OIL_TEMPERATURE"><description>Oil temperature above its limit.</description></entry>
      <entry value="8" name="ENGINE_ALERT_OIL_FILTER_BYPASS"><description>Oil filter impending bypass.</description></entry>
      <entry value="16" name="ENGINE_ALERT_REVERSER_UNLOCKED"><description>Reverser unlocked (amber REV).</description></entry>
      <entry value="32" name="ENGINE_ALERT_REVERSER_DEPLOYED"><description>Reverser deployed (green REV).</description></entry>
      <entry value="64" name="ENGINE_ALERT_STARTER_CUTOUT"><description>STARTER CUTOUT.</description></entry>
      <entry value="128" name="ENGINE_ALERT_EGT_EXCEEDANCE"><description>EGT above the limit in force (latched).</description></entry>
      <entry value="256" name="ENGINE_ALERT_AUTOSTART_FAULT"><description>The autostart gave up.</description></entry>
      <entry value="512" name="ENGINE_ALERT_FIRE"><description>FIRE ENG.</description></entry>
      <entry value="1024" name="ENGINE_ALERT_FIRE_LOOP_FAULT"><description>FIRE LOOP FAULT.</description></entry>
      <entry value="2048" name="ENGINE_ALERT_OIL_CHIP"><description>Debris on the magnetic chip detector.</description></entry>
    </enum>
    <enum name="ENGINE_INDICATION_INVALID" bitmask="true">
      <description>Indications whose sensor has failed off (the display blanks; the value reads the bottom of its range).</description>
      <entry value="1" name="ENGINE_INDICATION_INVALID_N1"><description>N1.</description></entry>
      <entry value="2" name="ENGINE_INDICATION_INVALID_N2"><description>N2.</description></entry>
      <entry value="4" name="ENGINE_INDICATION_INVALID_EGT"><description>EGT.</description></entry>
      <entry value="8" name="ENGINE_INDICATION_INVALID_FUEL_FLOW"><description>Fuel flow.</description></entry>
      <entry value="16" name="ENGINE_INDICATION_INVALID_OIL_PRESSURE"><description>Oil pressure.</description></entry>
      <entry value="32" name="ENGINE_INDICATION_INVALID_OIL_TEMPERATURE"><description>Oil temperature.</description></entry>
      <entry value="64" name="ENGINE_INDICATION_INVALID_OIL_QUANTITY"><description>Oil quantity.</description></entry>
      <entry value="128" name="ENGINE_INDICATION_INVALID_VIBRATION"><description>Vibration.</description></entry>
    </enum>
  </enums>
  <messages>
    <message id="44000" name="ENGINE_MALFUNCTION_INFO">
      <description>One entry of the malfunction catalogue. Sent on MAV_CMD_REQUEST_MESSAGE with param2 = the index (-1: every entry, in index order).</description>
      <field type="uint8_t" name="index">Catalogue index (MAV_CMD_ENGINE_MALFUNCTION param 2).</field>
      <field type="uint8_t" name="count">Number of entries in the catalogue.</field>
      <field type="uint8_t" name="kind" enum="ENGINE_MALFUNCTION_KIND">What its value means.</field>
      <field type="uint8_t" name="engines" display="bitmask">Engines where it is available: bit k = engine k+1.</field>
      <field type="char[32]" name="id">Catalogue id (e.g. engine-fire).</field>
      <field type="char[16]" name="system">System (gas path, combustion, fuel, oil, start, reverser, fire, sensors, control).</field>
    </message>
    <message id="44001" name="ENGINE_INDICATION">
      <description>One engine's cockpit indications, the ICD's propulsion/engine[i]/indicated/ and alert/ values of one frame, with its regime and active malfunctions. Streamed at 4 Hz per engine by default (MAV_CMD_SET_MESSAGE_INTERVAL changes it).</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Simulation time of the frame.</field>
      <field type="uint64_t" name="malfunctions" display="bitmask">Active malfunctions: bit k = catalogue index k.</field>
      <field type="float" name="n1" units="%">N1 as the EICAS shows it.</field>
      <field type="float" name="n2" units="%">N2 as the EICAS shows it.</field>
      <field type="float" name="egt" units="degC">EGT (thermocouples).</field>
      <field type="float" name="egt_max" units="degC">Highest indicated EGT remembered.</field>
      <field type="float" name="fuel_flow">Fuel flow indication, lbm/h (pph, as the ICD's indicated/fuel-flow-pph).</field>
      <field type="float" name="oil_pressure">Oil pressure, psi.</field>
      <field type="float" name="oil_temperature" units="degC">Oil temperature.</field>
      <field type="float" name="oil_quantity">Oil quantity, US quarts.</field>
      <field type="float" name="vibration_n1">Fan vibration, AVM units 0..5.</field>
      <field type="float" name="vibration_n2">Core vibration, AVM units 0..5.</field>
      <field type="uint16_t" name="alerts" enum="ENGINE_ALERT" display="bitmask">Cockpit alerts.</field>
      <field type="uint8_t" name="instance">Engine 1..4.</field>
      <field type="uint8_t" name="phase">Regime code (ICD propulsion/engine[i]/phase: 0 off, 1 crank, 2 lightoff, 3 start, 4 run, 5 windmill, 6 rundown).</field>
      <field type="uint8_t" name="model">Engine model: 0 aerothermo, 1 transfer function.</field>
      <field type="uint8_t" name="invalid" enum="ENGINE_INDICATION_INVALID" display="bitmask">Indications whose sensor has failed off.</field>
    </message>
  </messages>
</mavlink>
