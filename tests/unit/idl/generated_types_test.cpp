// The decisive check: samples serialised by the product's fastddsgen-generated types (Fast CDR
// 1.0, as Fast DDS 2.9 publishes them) decode to the same values, field by field.

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "maglev/idl/decoder.hpp"
#include "maglev_bogiePubSubTypes.h"
#include "maglev_commonPubSubTypes.h"
#include "published_bytes.hpp"
#include "test_support.hpp"

namespace maglev::idl {
namespace {

using test::Bytes;

using test::publish;
using test::publish_big_endian;

void fill_stamp(maglev::StepStamp& stamp) {
  stamp.run_id(0xA1B2C3D4u);
  stamp.step(0x0102030405060708ull);
  stamp.sim_time_ns(-1234567890123LL);
}

void expect_stamp(const std::vector<Value>& values) {
  ASSERT_GE(values.size(), 3u);
  EXPECT_EQ(values[0], Value(std::uint64_t{0xA1B2C3D4u}));
  EXPECT_EQ(values[1], Value(std::uint64_t{0x0102030405060708ull}));
  EXPECT_EQ(values[2], Value(std::int64_t{-1234567890123LL}));
}

class GeneratedTypes : public ::testing::Test {
 protected:
  const TypeLibrary library_ = test::project_library();
};

TEST_F(GeneratedTypes, PlantStateDecodesFieldByField) {
  bogie::PlantState state;
  fill_stamp(state.stamp());
  state.z_m(0.0125);
  state.alpha_rad(-1.5e-3);
  state.beta_rad(2.25e-4);
  state.z_rate_m_s(-0.5);
  state.alpha_rate_rad_s(1.0 / 3.0);
  state.beta_rate_rad_s(-7.0);
  state.pole_gap_m({0.011, 0.012, 0.013, 0.014});
  state.pole_force_n({1001.5, 1002.5, 1003.5, 1004.5});
  state.coil_force_n({-1.0, -2.0, -3.0, -4.0});
  state.disturbance().force_z_n(-250.0);
  state.disturbance().torque_alpha_nm(12.5);
  state.disturbance().torque_beta_nm(-12.5);
  state.disturbance().pole_load_n({10.0, 20.0, 30.0, 40.0});

  const Bytes bytes = publish<bogie::PlantStatePubSubType>(state);
  const Decoder decoder(library_, "maglev::bogie::PlantState");
  std::vector<Value> values;
  EXPECT_EQ(decoder.decode(bytes, values), bytes.size());
  ASSERT_EQ(values.size(), decoder.columns().size());

  std::vector<Value> expected = {std::uint64_t{0xA1B2C3D4u},
                                 std::uint64_t{0x0102030405060708ull},
                                 std::int64_t{-1234567890123LL},
                                 0.0125,
                                 -1.5e-3,
                                 2.25e-4,
                                 -0.5,
                                 1.0 / 3.0,
                                 -7.0};
  for (const double v : state.pole_gap_m()) expected.emplace_back(v);
  for (const double v : state.pole_force_n()) expected.emplace_back(v);
  for (const double v : state.coil_force_n()) expected.emplace_back(v);
  expected.insert(expected.end(), {-250.0, 12.5, -12.5, 10.0, 20.0, 30.0, 40.0});
  ASSERT_EQ(values.size(), expected.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(values[i], expected[i]) << decoder.columns()[i].path;
  }
  EXPECT_EQ(bytes.size(), 4u + 24u + 25u * 8u);  // no padding anywhere after the stamp
  EXPECT_EQ(decoder.decode(publish_big_endian(state)), values);
}

TEST_F(GeneratedTypes, GapMeasurementCoilCommandAndCoilCurrent) {
  bogie::GapMeasurement gaps;
  fill_stamp(gaps.stamp());
  gaps.gap_m({0.01, 0.02, 0.03, 0.04});
  gaps.status({0u, 1u, 2u, 4u});
  const std::vector<Value> gap_values = Decoder(library_, "maglev::bogie::GapMeasurement")
                                            .decode(publish<bogie::GapMeasurementPubSubType>(gaps));
  expect_stamp(gap_values);
  EXPECT_EQ(std::vector<Value>(gap_values.begin() + 3, gap_values.end()),
            (std::vector<Value>{0.01, 0.02, 0.03, 0.04, std::uint64_t{0}, std::uint64_t{1},
                                std::uint64_t{2}, std::uint64_t{4}}));

  bogie::CoilCommand command;
  fill_stamp(command.stamp());
  command.voltage_v({12.0, -12.0, 0.5, -0.5});
  const std::vector<Value> command_values =
      Decoder(library_, "maglev::bogie::CoilCommand")
          .decode(publish<bogie::CoilCommandPubSubType>(command));
  expect_stamp(command_values);
  EXPECT_EQ(std::vector<Value>(command_values.begin() + 3, command_values.end()),
            (std::vector<Value>{12.0, -12.0, 0.5, -0.5}));

  bogie::CoilCurrent current;
  fill_stamp(current.stamp());
  current.current_a({1.0, 2.0, 3.0, 4.0});
  current.voltage_v({5.0, 6.0, 7.0, 8.0});
  current.status({3u, 0u, 1u, 2u});
  const Bytes current_bytes = publish<bogie::CoilCurrentPubSubType>(current);
  const std::vector<Value> current_values =
      Decoder(library_, "maglev::bogie::CoilCurrent").decode(current_bytes);
  expect_stamp(current_values);
  EXPECT_EQ(std::vector<Value>(current_values.begin() + 3, current_values.end()),
            (std::vector<Value>{1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, std::uint64_t{3},
                                std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{2}}));
  EXPECT_EQ(current_bytes.size(), 4u + 24u + 64u + 16u);
}

TEST_F(GeneratedTypes, ParticipantStatusWithStringsAndEnum) {
  const Decoder decoder(library_, "maglev::control::ParticipantStatus");
  // Strings of every length modulo 4 move the members after them across alignments.
  for (const std::string& name : {std::string(), std::string("p"), std::string("pl"),
                                  std::string("pla"), std::string("plant")}) {
    SCOPED_TRACE("name '" + name + "'");
    control::ParticipantStatus status;
    status.name(name);
    status.run_id(77);
    status.state(control::ParticipantState::DONE);
    status.completed_step(-1);
    status.digest(0xFEDCBA9876543210ull);
    status.samples_published(123456789);
    status.detail("waiting for \"controller\"\n");
    status.summary_json(std::string(300, 'j'));  // beyond fastddsgen's default 255 bound
    const std::vector<Value> expected = {name,
                                         std::uint64_t{77},
                                         std::string("DONE"),
                                         std::int64_t{-1},
                                         std::uint64_t{0xFEDCBA9876543210ull},
                                         std::uint64_t{123456789},
                                         std::string("waiting for \"controller\"\n"),
                                         std::string(300, 'j')};
    const Bytes bytes = publish<control::ParticipantStatusPubSubType>(status);
    std::vector<Value> values;
    EXPECT_EQ(decoder.decode(bytes, values), bytes.size());
    EXPECT_EQ(values, expected);
    EXPECT_EQ(decoder.decode(publish_big_endian(status)), expected);
  }
}

TEST_F(GeneratedTypes, StepGrant) {
  control::StepGrant grant;
  grant.run_id(9);
  grant.through_step(640);
  grant.final_step(1000);
  grant.complete(false);
  grant.abort(true);
  grant.reason("plant failed");
  const Bytes bytes = publish<control::StepGrantPubSubType>(grant);
  EXPECT_EQ(Decoder(library_, "maglev::control::StepGrant").decode(bytes),
            (std::vector<Value>{std::uint64_t{9}, std::int64_t{640}, std::int64_t{1000}, false,
                                false, std::int64_t{0}, true, std::string("plant failed")}));
}

}  // namespace
}  // namespace maglev::idl
