<?xml version="1.0" encoding="UTF-8" ?>
<!-- dart QoS profiles, one data_writer and one data_reader profile per topic class
     (docs/topics.md). Loaded by every dart participant (common/dds/src/participant.cc) before
     its participant profile; common/dds/include/dart/dds/qos.h has the same values as code
     defaults and tests/unit/dds/qos_test.cc checks that both agree. Names:
     dart_CLASS_writer and dart_CLASS_reader with CLASS one of
     status, control, goals, work, models, realtime. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <!-- resourceLimitsQos 0 = unlimited: keyed topics would otherwise stop at Fast DDS's default
       of 10 instances (10 services, 10 jobs). -->
  <profiles>
    <!-- dart/status: ServiceStatus heartbeats. Transient-local keep-last 1 per service (keyed), so a late monitor gets every live service's latest status; MANUAL_BY_TOPIC liveliness with a 2 s lease: a service that stops heartbeating (every 0.5 s) is reported not alive. -->
    <data_writer profile_name="dart_status_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>0</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <reliability><kind>RELIABLE</kind></reliability>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>2</sec><nanosec>0</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>500000000</nanosec></announcement_period>
        </liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="dart_status_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>0</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <reliability><kind>RELIABLE</kind></reliability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>2</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>
    <!-- dart/pipeline/command, dart/pipeline/state, dart/archive/stats: small, latest value matters, late joiners get it. -->
    <data_writer profile_name="dart_control_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>0</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <reliability><kind>RELIABLE</kind></reliability>
      </qos>
    </data_writer>
    <data_reader profile_name="dart_control_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>0</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <reliability><kind>RELIABLE</kind></reliability>
      </qos>
    </data_reader>
    <!-- dart/goals: GoalBatch, reliable, a short queue. -->
    <data_writer profile_name="dart_goals_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>0</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>VOLATILE</kind></durability>
        <reliability><kind>RELIABLE</kind></reliability>
      </qos>
    </data_writer>
    <data_reader profile_name="dart_goals_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>0</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>VOLATILE</kind></durability>
        <reliability><kind>RELIABLE</kind></reliability>
      </qos>
    </data_reader>
    <!-- dart/eval/jobs, dart/eval/results: no job or result may be dropped (keep-all); clips are tens of KB, fragmented. Data sharing off: with it (Fast DDS's AUTO), a keep-all writer of unlimited history of a bounded type (dart/deploy/status's DeployTransition) failed its first write with OUT_OF_RESOURCES (Fast DDS 2.9.1); the unbounded job and result types never used it. -->
    <data_writer profile_name="dart_work_writer">
      <topic>
        <historyQos><kind>KEEP_ALL</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>0</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>VOLATILE</kind></durability>
        <reliability><kind>RELIABLE</kind></reliability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="dart_work_reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>0</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>VOLATILE</kind></durability>
        <reliability><kind>RELIABLE</kind></reliability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <!-- dart/models: checkpoints of megabytes; transient-local so a restarted evaluator gets the latest model; asynchronous publish so a write does not block on fragmenting. -->
    <data_writer profile_name="dart_models_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>0</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <reliability><kind>RELIABLE</kind></reliability>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
      </qos>
    </data_writer>
    <data_reader profile_name="dart_models_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>0</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <reliability><kind>RELIABLE</kind></reliability>
      </qos>
    </data_reader>
    <!-- rt/lowcmd, rt/lowstate: as unitree_sdk2, best effort, only the latest sample. -->
    <data_writer profile_name="dart_realtime_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>0</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>VOLATILE</kind></durability>
        <reliability><kind>BEST_EFFORT</kind></reliability>
      </qos>
    </data_writer>
    <data_reader profile_name="dart_realtime_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>0</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <durability><kind>VOLATILE</kind></durability>
        <reliability><kind>BEST_EFFORT</kind></reliability>
      </qos>
    </data_reader>
  </profiles>
</dds>