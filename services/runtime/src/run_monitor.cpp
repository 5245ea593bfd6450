#include "maglev/runtime/run_monitor.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <mutex>

#include "maglev/runtime/dds_context.hpp"
#include "maglev_commonPubSubTypes.h"

namespace maglev::runtime {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

class RunMonitor::Impl final : public DataReaderListener {
 public:
  Impl(const deployment::DdsSettings& settings, const std::vector<std::string>& participants,
       MonitorCallbacks callbacks, const std::string& reader_profile)
      : run_id_(settings.run_id), callbacks_(std::move(callbacks)) {
    // A SUPER_CLIENT of a discovery server: it matches writers it has no peer endpoint of.
    dds_ =
        std::make_unique<DdsContext>("monitor", settings, DiscoveryRole::kSuperClient, "observer");
    const TypeSupport status_type(
        std::make_unique<control::ParticipantStatusPubSubType>().release());
    for (const auto& name : participants)
      dds_->create_reader(dds_->topic(status_topic(name), status_type), reader_profile, this,
                          StatusMask::data_available());
    dds_->create_reader(
        dds_->topic(kGrantTopic,
                    TypeSupport(std::make_unique<control::StepGrantPubSubType>().release())),
        reader_profile, this, StatusMask::data_available());
  }
  ~Impl() override { dds_.reset(); }

  void on_data_available(DataReader* reader) override {
    const std::lock_guard lock(mutex_);  // one callback at a time, whichever reader
    SampleInfo info;
    if (reader->get_topicdescription()->get_name() == kGrantTopic) {
      control::StepGrant grant;
      while (reader->take_next_sample(&grant, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data || grant.run_id() != run_id_ || !callbacks_.on_grant) continue;
        callbacks_.on_grant({grant.through_step(), grant.final_step(), grant.complete(),
                             grant.abort(), grant.reason()});
      }
      return;
    }
    control::ParticipantStatus status;
    while (reader->take_next_sample(&status, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || status.run_id() != run_id_ || !callbacks_.on_status) continue;
      callbacks_.on_status({status.name(), static_cast<int>(status.state()),
                            status.completed_step(), status.detail(), status.summary_json(),
                            status.digest(), status.samples_published()});
    }
  }

 private:
  std::uint32_t run_id_;
  MonitorCallbacks callbacks_;
  std::mutex mutex_;
  std::unique_ptr<DdsContext> dds_;
};

RunMonitor::RunMonitor(const deployment::DdsSettings& settings,
                       const std::vector<std::string>& participants, MonitorCallbacks callbacks,
                       const std::string& reader_profile)
    : impl_(std::make_unique<Impl>(settings, participants, std::move(callbacks), reader_profile)) {}

RunMonitor::~RunMonitor() = default;

}  // namespace maglev::runtime
