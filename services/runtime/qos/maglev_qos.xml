<?xml version="1.0" encoding="UTF-8" ?>
<!-- QoS of every maglev DDS entity. Fast DDS 2.9 defaults are not used on purpose: a
     DataWriter defaults to TRANSIENT_LOCAL and a DataReader to BEST_EFFORT, so both sides are
     set explicitly here (../shared/reference/fastdds_notes.md). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="maglev_participant">
      <rtps>
        <builtin>
          <discovery_config>
            <!-- A participant that dies is dropped after this long (liveliness below is faster). -->
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
            <!-- Announce often at start so a run's processes match in well under a second. -->
            <initialAnnouncements>
              <count>10</count>
              <period><nanosec>50000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- Lockstep data: reliable and volatile. Depth bounds how far a writer may run ahead of
         its slowest reader; the clock's window (<= 128 steps) keeps every run well inside it.
         Data-sharing is OFF here: in Fast DDS 2.9.1 a data-sharing reader can spin forever
         in DataSharingListener::process_new_data and hang its own teardown
         (eProsima/Fast-DDS #6490, fixed upstream in 2026, not in Debian's 2.9.1); we met it
         as processes that never exit. `deployment { data_sharing: true }` (or maglev-run's
         data-sharing flag) turns it on for these two profiles, with the teardown order that
         avoids the hang (runtime::DdsContext, docs/architecture.md "Data-sharing"); on two
         cores it is slower, so it is off by default. -->
    <data_writer profile_name="maglev_data_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>512</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>1</sec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <!-- Fast DDS's 3 s default heartbeat delays late joiners (and every status that missed
           a reader) by seconds; 50 ms keeps start-up and repair quick. -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="maglev_data_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>512</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- Observers outside the lockstep (maglev-live): best effort, so a writer never waits for
         them, never repairs for them and keeps nothing for them; a slow observer loses
         samples, the run loses nothing. -->
    <data_reader profile_name="maglev_observer_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- The same observers' view of the statuses and grants: best effort too (a reliable reader
         would make every status writer repair and wait on acknowledgements for it), and
         transient local, so what is already published reaches an observer that joins late. -->
    <data_reader profile_name="maglev_observer_control_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>2</sec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <!-- Control (status, grants): the latest value per instance, kept for late joiners.
         Liveliness lets the clock notice a participant that died or hung. -->
    <data_writer profile_name="maglev_control_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>1</sec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>2</sec></lease_duration>
          <announcement_period><nanosec>500000000</nanosec></announcement_period>
        </liveliness>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <!-- Fast DDS's 3 s default heartbeat delays late joiners (and every status that missed
           a reader) by seconds; 50 ms keeps start-up and repair quick. -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="maglev_control_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>2</sec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>
  </profiles>
</dds>
