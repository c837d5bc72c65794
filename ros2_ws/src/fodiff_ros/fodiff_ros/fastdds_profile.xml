<?xml version="1.0" encoding="UTF-8" ?>
<!--
  The Fast DDS profile of fodiff's node processes (fodiff_ros.tuning): the writers' defaults.
  ROS QoS (reliability, durability, history) still comes from the nodes; this sets only what
  ROS does not expose. Why: once a KEEP_LAST history is full (depth 1000, so from step 1000
  on), Fast DDS piggybacks a heartbeat on every sample, and every reader answers each one with
  an ACKNACK, which wakes threads in every process each step (docs/design-notes.md). A
  periodic heartbeat every 0.1 s keeps repairs of lost samples prompt (UDP between machines).
-->
<dds xmlns="http://www.eprosima.com">
  <profiles>
    <data_writer profile_name="fodiff_writer" is_default_profile="true">
      <qos>
        <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
      </qos>
      <times>
        <heartbeat_period>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeat_period>
      </times>
    </data_writer>
  </profiles>
</dds>
