<?xml version="1.0"?>
<!-- vigil project dialect: the arm and gripper messages MAVLink lacks.
     Ids 42400-42409 are reserved for this dialect. Regenerate the Python module with
     `python -m vigil.hal.serial.dialect.generate` after editing this file. -->
<mavlink>
  <include>minimal.xml</include>
  <version>1</version>
  <dialect>0</dialect>
  <messages>
    <message id="42400" name="ARM_JOINT_TARGET">
      <description>Move the arm's joints to target positions at no more than max_speed.</description>
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
      <field type="float[6]" name="position" units="rad">Joint targets, base to wrist.</field>
      <field type="float" name="max_speed" units="rad/s">Speed limit for every joint (0: device default).</field>
    </message>
    <message id="42401" name="ARM_JOINT_STATE">
      <description>Measured joint positions and velocities.</description>
      <field type="uint64_t" name="time_usec" units="us">Timestamp (device clock).</field>
      <field type="float[6]" name="position" units="rad">Joint positions, base to wrist.</field>
      <field type="float[6]" name="velocity" units="rad/s">Joint velocities.</field>
    </message>
    <message id="42404" name="ARM_HALT">
      <description>Stop every joint and the gripper where they are now, and hold.</description>
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
    </message>
    <message id="42402" name="GRIPPER_COMMAND">
      <description>Open or close the gripper.</description>
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
      <field type="uint8_t" name="close">1: close, 0: open.</field>
    </message>
    <message id="42403" name="GRIPPER_STATE">
      <description>Gripper opening and grasp state.</description>
      <field type="uint64_t" name="time_usec" units="us">Timestamp (device clock).</field>
      <field type="float" name="opening" units="m">Distance between the finger pads.</field>
      <field type="uint8_t" name="closed">1: closing or closed, 0: opening or open.</field>
      <field type="uint8_t" name="holding">1: an object is held between the pads.</field>
      <field type="uint8_t" name="moving">1: the fingers are moving.</field>
    </message>
  </messages>
</mavlink>
