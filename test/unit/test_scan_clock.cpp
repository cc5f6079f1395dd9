// Scan stamps from the sensor's 24-bit millisecond clock: its wrap-around, a drifting sensor
// clock over hours, a new stream after a device reset, the receive-time and filtered modes.
#include "reflection_classifier/scip/scan_clock.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace rc = reflection_classifier;
namespace scip = rc::scip;

namespace {

constexpr uint32_t kWrap = 1u << 24;

// The sensor's stamp for host time `host_ms`: its clock `offset_ms` ahead at the epoch, running
// `drift` faster.
uint32_t sensorStamp(double host_ms, double offset_ms, double drift = 0.0) {
  const double sensor = host_ms * (1.0 + drift) + offset_ms;
  return static_cast<uint32_t>(static_cast<int64_t>(std::floor(sensor)) % kWrap);
}

scip::StampOptions calibrated() {
  scip::StampOptions options;
  options.calibrate_time = true;
  return options;
}

}  // namespace

TEST(ScanClock, TheSensorClockUnwrapsAcrossItsWrap) {
  const double offset_ms = kWrap - 500.0;  // the sensor clock wraps 500 ms after the epoch
  for (double host_ms = 0.0; host_ms < 1000.0; host_ms += 25.0) {
    // The stamp was taken 2 ms before it is read.
    const uint32_t sensor = sensorStamp(host_ms - 2.0, offset_ms);
    EXPECT_NEAR(scip::unwrapSensorClock(sensor, host_ms, offset_ms), host_ms - 2.0, 1.0) << host_ms;
  }
}

TEST(ScanClock, ADriftingSensorClockIsFollowedOverSeveralWraps) {
  // 100 ppm fast: 3.6 s ahead after ten hours, over two wraps of 4.66 h.
  const double drift = 1e-4, offset_ms = 1234567.0;
  scip::ScanClock clock(calibrated(), 0.025, offset_ms);
  for (double host_s = 0.0; host_s < 36000.0; host_s += 599.0) {
    const uint32_t sensor = sensorStamp(host_s * 1000.0, offset_ms, drift);
    EXPECT_NEAR(clock.stamp(sensor, host_s + 0.003, host_s + 0.004), host_s * (1.0 + drift), 0.002)
        << host_s;
  }
}

TEST(ScanClock, ANewStreamAfterADeviceResetUsesItsOwnCalibration) {
  // The first stream: the sensor clock 4000 s ahead.
  scip::ScanClock first(calibrated(), 0.025, 4.0e6);
  EXPECT_NEAR(first.stamp(sensorStamp(10000.0, 4.0e6), 10.001, 10.002), 10.0, 1e-3);
  // The device restarted: its clock begins at 0 again, the new stream measured that.
  scip::ScanClock second(calibrated(), 0.025, -1500.0);  // rebooted 1.5 s after the new epoch
  EXPECT_NEAR(second.stamp(sensorStamp(2000.0, -1500.0), 2.001, 2.002), 2.0, 1e-3);
  EXPECT_NEAR(second.stamp(sensorStamp(3000.0, -1500.0), 3.001, 3.002), 3.0, 1e-3);
  // The first stream's calibration would put the new stamps hours off: each stream measures.
  EXPECT_GT(std::abs(first.stamp(sensorStamp(3000.0, -1500.0), 3.001, 3.002) - 3.0), 3600.0);
}

TEST(ScanClock, WithoutCalibrationTheStampIsTheReceiveTimeLessOnePeriod) {
  scip::StampOptions options;
  options.time_offset = 0.01;
  scip::ScanClock clock(options, 0.025, 777.0);  // an offset without calibrate_time is unused
  EXPECT_DOUBLE_EQ(clock.stamp(123, 5.0, 5.1), 5.0 - 0.025 + 0.01);
  // A calibration that failed leaves the receive time too.
  scip::ScanClock failed(calibrated(), 0.025, std::nullopt);
  EXPECT_DOUBLE_EQ(failed.stamp(123, 5.0, 5.1), 5.0 - 0.025);
}

namespace {

// A 40 Hz sensor's clock, 300 ms short of its wrap at host time 0, mapped by synchronize_time.
scip::ScanClock synchronizedClock() {
  scip::StampOptions options;
  options.synchronize_time = true;
  return scip::ScanClock(options, 0.025, std::nullopt);
}

// The stamp of the scan started at host time `taken_s` and received at `received_s`: at the
// earliest one period later, once the sensor has measured it.
double stampOf(scip::ScanClock& clock, double taken_s, double received_s) {
  return clock.stamp(sensorStamp(taken_s * 1000.0, kWrap - 300.0), received_s, 0.0);
}

}  // namespace

TEST(ScanClock, SynchronizedStampsTakeTheLeastLatency) {
  scip::ScanClock clock = synchronizedClock();
  double stamp = 0.0;
  for (int i = 0; i < 40; ++i) {
    const double host_s = 0.025 * i;
    stamp = stampOf(clock, host_s, host_s + 0.025 + (i % 3 == 0 ? 0.002 : 0.012));
  }
  EXPECT_NEAR(stamp, 0.025 * 39 + 0.002, 1e-3);
}

TEST(ScanClock, ADeliveryHeldBackKeepsTheTimeItWasTaken) {
  // Scan 100 held back 0.3 s by the network and the 12 behind it delivered right after it:
  // stamped on receipt they would be 0.3 s late and a microsecond apart; from the sensor's
  // clock each keeps its own time, one period after the one before.
  scip::ScanClock clock = synchronizedClock();
  double received = 0.0;
  for (int i = 0; i < 140; ++i) {
    const double taken_s = 0.025 * i;
    received = std::max(taken_s + 0.027 + (i == 100 ? 0.3 : 0.0), received + 1e-6);
    EXPECT_NEAR(stampOf(clock, taken_s, received), taken_s + 0.002, 1e-3) << "scan " << i;
  }
  scip::ScanClock on_receipt(scip::StampOptions(), 0.025, std::nullopt);
  EXPECT_NEAR(on_receipt.stamp(0, 0.025 * 100 + 0.327, 0.0), 0.025 * 100 + 0.302, 1e-9);
}
