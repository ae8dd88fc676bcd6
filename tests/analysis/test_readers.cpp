// IMU and track readers: layouts (WitMotion Chinese/English, plain CSV, DLTdv xypts,
// fgc track), midnight wrap, and the error cases (unknown layout lists the columns,
// empty / NaN-only files, a file cut mid-line).
#include <gtest/gtest.h>

#include <cmath>

#include "fgc/analysis/attitude.h"
#include "fgc/analysis/imu_log.h"
#include "fgc/analysis/track.h"
#include "fgc/util/csv.h"
#include "fgc/util/units.h"
#include "tests/analysis/synthetic.h"

namespace fgc::analysis {
namespace {

util::Expected<ImuLog> ImuFromText(const std::string& text) {
  return ParseImuLogText(text, "log.csv");
}

util::Expected<Track> TrackFromText(const std::string& text, const TrackReadOptions& o) {
  return ParseTrackText(text, "track.csv", o);
}

std::string Message(const util::Status& s) { return s.message(); }

TEST(ImuReader, ChineseHeaderAsLogged) {
  const std::string text =
      "\xEF\xBB\xBF时间,设备名称,片上时间(),加速度X(g),加速度Y(g),加速度Z(g),角速度X(°/s),"
      "角速度Y(°/s),角速度Z(°/s),角度X(°),角度Y(°),角度Z(°),磁场X(ʯt),温度(℃)\n"
      " 16:34:35.564,COM11,, 0.072, -0.064, -0.970, -0.183, 0.000, 0.000, 0.033, 0.066, "
      "0.126, -384.944, 33.02,,,,,,\n"
      " 16:34:35.575,COM11,, 0.066, -0.063, -0.970, -0.061, 0.122, -0.122, 0.033, 0.066, "
      "0.143, -388.472, 33.02,,,,,,\n"
      " 16:34:35.575,COM11,, 0.066, -0.063, -0.970, -0.061, 0.122, -0.122, 0.033, 0.066, "
      "0.143, -388.472, 33.02,,,,,,\n";
  auto log = ImuFromText(text);
  ASSERT_TRUE(log.ok()) << Message(log.status());
  EXPECT_EQ(log->layout, ImuLayout::kWitMotionChinese);
  ASSERT_EQ(log->time_s.size(), 2u);  // the repeated stamp is dropped
  EXPECT_EQ(log->dropped_samples, 1);
  EXPECT_NEAR(log->time_s[1], 0.011, 1e-9);
  EXPECT_NEAR(log->angle_rad[2][1] / util::kRadPerDeg, 0.143, 1e-12);
  EXPECT_NEAR(log->gyro_rad_s[0][0] / util::kRadPerDeg, -0.183, 1e-12);
}

TEST(ImuReader, EnglishHeaderAcrossMidnightMatchesTheDirectLog) {
  testing::SynthImu s;
  const ImuLog direct = testing::MakeImuLog(s);
  auto log = ImuFromText(testing::MakeWitMotionEnglish(direct, 86400.0 - 10.0));
  ASSERT_TRUE(log.ok()) << Message(log.status());
  EXPECT_EQ(log->layout, ImuLayout::kWitMotionEnglish);
  EXPECT_EQ(log->midnight_wraps, 1);
  ASSERT_EQ(log->time_s.size(), direct.time_s.size());
  EXPECT_NEAR(log->time_s.back(), direct.time_s.back(), 1e-6);
  AttitudeOptions o;
  auto a = AnalyseAttitude(*log, o), b = AnalyseAttitude(direct, o);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->cycles, b->cycles);
  EXPECT_NEAR(a->period_s, b->period_s, 1e-9);
  for (int ax = 0; ax < 3; ++ax)
    EXPECT_NEAR(a->axes[ax].mean_p2p_rad() / util::kRadPerDeg,
                b->axes[ax].mean_p2p_rad() / util::kRadPerDeg, 2e-3);
}

TEST(ImuReader, OldWitMotionNamesAndDateTimeStamps) {
  auto log = ImuFromText(
      "time,AccX(g),AsX(°/s),AsY(°/s),AsZ(°/s),AngleX(°),AngleY(°),AngleZ(°)\n"
      "2023-10-19 23:59:59.990,0,1,2,3,4,5,179.5\n"
      "2023-10-20 00:00:00.000,0,1,2,3,4,5,-179.5\n");
  ASSERT_TRUE(log.ok()) << Message(log.status());
  EXPECT_NEAR(log->time_s[1], 0.01, 1e-9);
  EXPECT_NEAR(log->angle_rad[2][1] / util::kRadPerDeg, 180.5, 1e-9);  // unwrapped
}

TEST(ImuReader, PlainAnglesDifferentiateForGyro) {
  auto log = ImuFromText("time_s,roll_deg,pitch_deg,yaw_deg\n0,0,0,0\n0.1,1,0,0\n0.2,2,0,-1\n");
  ASSERT_TRUE(log.ok()) << Message(log.status());
  EXPECT_EQ(log->layout, ImuLayout::kPlainAngles);
  EXPECT_TRUE(log->gyro_from_angles);
  EXPECT_NEAR(log->gyro_rad_s[0][1] / util::kRadPerDeg, 10.0, 1e-9);  // 1 deg per 0.1 s
  EXPECT_NEAR(log->gyro_rad_s[2][2] / util::kRadPerDeg, -10.0, 1e-9);
  EXPECT_NEAR(log->time_s[2], 0.2, 1e-12);
}

TEST(ImuReader, UnknownLayoutListsTheColumns) {
  auto log = ImuFromText("foo,bar,Angle X(°)\n1,2,3\n");
  ASSERT_FALSE(log.ok());
  EXPECT_NE(Message(log.status()).find("unknown IMU log layout"), std::string::npos);
  EXPECT_NE(Message(log.status()).find("(found: foo, bar, Angle X(°))"), std::string::npos)
      << Message(log.status());
}

TEST(ImuReader, EmptyHeaderOnlyNanAndCutFilesAreErrors) {
  EXPECT_FALSE(ImuFromText("").ok());
  auto header_only = ImuFromText("time_s,roll_deg,pitch_deg,yaw_deg\n");
  ASSERT_FALSE(header_only.ok());
  EXPECT_NE(Message(header_only.status()).find("no data rows"), std::string::npos);
  auto nan = ImuFromText("time_s,roll_deg,pitch_deg,yaw_deg\n0,NaN,NaN,NaN\n0.1,NaN,NaN,NaN\n");
  ASSERT_FALSE(nan.ok());
  EXPECT_NE(Message(nan.status()).find("log.csv:2"), std::string::npos) << Message(nan.status());
  const std::string head =
      "时间,角速度X(°/s),角速度Y(°/s),角速度Z(°/s),角度X(°),角度Y(°),角度Z(°)\n";
  auto cut = ImuFromText(head + " 10:00:00.000,1,2,3,4,5,6\n 10:00:00.010,1,2,3,4\n");
  ASSERT_FALSE(cut.ok());
  EXPECT_NE(Message(cut.status()).find("log.csv:3"), std::string::npos) << Message(cut.status());
  EXPECT_NE(Message(cut.status()).find("cut mid-line"), std::string::npos);
  auto bad_time = ImuFromText(head + " 10:00:xx,1,2,3,4,5,6\n");
  ASSERT_FALSE(bad_time.ok());
  EXPECT_NE(Message(bad_time.status()).find("HH:MM:SS"), std::string::npos);
}

TEST(TrackReader, XyptsNeedsFpsAndFlipsY) {
  TrackReadOptions o;
  auto no_fps = TrackFromText("pt1_cam1_X,pt1_cam1_Y\n1,2\n", o);
  ASSERT_FALSE(no_fps.ok());
  EXPECT_NE(Message(no_fps.status()).find("--fps"), std::string::npos);
  o.fps = 60;
  o.m_per_px = 1e-3;
  auto t = TrackFromText("pt1_cam1_X,pt1_cam1_Y\n1,2\nNaN,NaN\n3,4\n", o);
  ASSERT_TRUE(t.ok()) << Message(t.status());
  ASSERT_EQ(t->size(), 3u);
  EXPECT_FALSE(t->Valid(1));
  EXPECT_NEAR(t->y_up_m[2], -4e-3, 1e-15);
  EXPECT_NEAR(t->time_s[2], 2.0 / 60.0, 1e-15);
  o.point = 2;
  auto missing = TrackFromText("pt1_cam1_X,pt1_cam1_Y\n1,2\n", o);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(Message(missing.status()).find("pt2_cam1_X"), std::string::npos);
}

// DLTdv8 exports 1-based, y-up pixels; the defaults read 0-based, y-down ones (track.h).
TEST(TrackReader, XyptsOriginAndYDirection) {
  TrackReadOptions o;
  o.fps = 60;
  o.m_per_px = 1e-3;
  const std::string text = "pt1_cam1_X,pt1_cam1_Y\n10,20\n11,25\n";
  auto down0 = TrackFromText(text, o);
  ASSERT_TRUE(down0.ok()) << Message(down0.status());
  o.xypts_origin_px = 1;
  auto down1 = TrackFromText(text, o);
  ASSERT_TRUE(down1.ok());
  for (std::size_t i = 0; i < 2; ++i) {  // origin 1: one pixel less from the first pixel centre
    EXPECT_NEAR(down1->x_m[i], down0->x_m[i] - 1e-3, 1e-15);
    EXPECT_NEAR(down1->y_up_m[i], down0->y_up_m[i] + 1e-3, 1e-15);  // y down: up = -(y - 1)
  }
  o.xypts_origin_px = 0;
  o.xypts_y_up = true;
  auto up = TrackFromText(text, o);
  ASSERT_TRUE(up.ok());
  EXPECT_NEAR(up->y_up_m[1], 0.025, 1e-15);
  EXPECT_NEAR(up->x_m[1], down0->x_m[1], 1e-15);
  // The flip reverses the vertical displacement: +5 px in the file is up, not down.
  EXPECT_NEAR(up->y_up_m[1] - up->y_up_m[0], -(down0->y_up_m[1] - down0->y_up_m[0]), 1e-15);
  o.xypts_origin_px = 2;
  EXPECT_NE(Message(o.Validate()).find("xypts_origin_px: expected an integer in [0, 1], got 2"),
            std::string::npos)
      << Message(o.Validate());
}

TEST(TrackReader, FgcTrackUsesTagAndMetricColumns) {
  const std::string text =
      "frame,time_s,tag_id,cx_px,cy_px,tx_mm,ty_mm,tz_mm,reproj_px\n"
      "0,0.0,3,100,200,10,20,300,0.1\n"
      "0,0.0,5,400,200,40,20,300,0.1\n"
      "1,0.04,3,101,201,11,21,300,0.1\n"
      "3,0.12,3,103,203,13,23,300,0.1\n";
  TrackReadOptions o;
  auto several = TrackFromText(text, o);
  ASSERT_FALSE(several.ok());
  EXPECT_NE(Message(several.status()).find("several tags in the track (3, 5)"), std::string::npos);
  o.tag_id = 3;
  auto t = TrackFromText(text, o);
  ASSERT_TRUE(t.ok()) << Message(t.status());
  EXPECT_TRUE(t->metric_from_file);
  ASSERT_EQ(t->size(), 4u);  // frames 0..3, frame 2 missing -> NaN
  EXPECT_FALSE(t->Valid(2));
  EXPECT_NEAR(t->x_m[1], 0.011, 1e-15);
  EXPECT_NEAR(t->y_up_m[3], -0.023, 1e-15);
  o.prefer_metric = false;
  o.m_per_px = 1e-3;
  auto px = TrackFromText(text, o);
  ASSERT_TRUE(px.ok());
  EXPECT_NEAR(px->x_m[1], 0.101, 1e-15);
  o.tag_id = 7;
  auto absent = TrackFromText(text, o);
  ASSERT_FALSE(absent.ok());
  EXPECT_NE(Message(absent.status()).find("tags found: 3, 5"), std::string::npos);
}

TEST(TrackReader, UnknownLayoutAndCutLines) {
  TrackReadOptions o;
  o.fps = 60;
  auto u = TrackFromText("a,b\n1,2\n", o);
  ASSERT_FALSE(u.ok());
  EXPECT_NE(Message(u.status()).find("(found: a, b)"), std::string::npos);
  auto cut = TrackFromText("pt1_cam1_X,pt1_cam1_Y\n1,2\n3\n", o);
  ASSERT_FALSE(cut.ok());
  EXPECT_NE(Message(cut.status()).find("track.csv:3"), std::string::npos) << Message(cut.status());
  auto empty = TrackFromText("pt1_cam1_X,pt1_cam1_Y\n", o);
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(Message(empty.status()).find("no data rows"), std::string::npos);
}

// Fuzzing (tests/fuzz): huge values must give errors, not hangs or huge allocations.
TEST(ImuReader, HugeOrInfiniteAnglesAreErrorsNotHangs) {
  // The unwrap used to loop forever on inf and on angles like 1e300 deg.
  auto inf = ImuFromText("time_s,roll_deg,pitch_deg,yaw_deg\n0,1,2,3\n0.1,1,2,inf\n");
  ASSERT_FALSE(inf.ok());
  EXPECT_NE(Message(inf.status()).find("log.csv:3: column 'yaw_deg': angle inf out of range"),
            std::string::npos)
      << Message(inf.status());
  auto huge = ImuFromText("time_s,roll_deg,pitch_deg,yaw_deg\n0,1e300,2,3\n0.1,1,2,3\n");
  ASSERT_FALSE(huge.ok());
  EXPECT_NE(Message(huge.status()).find("log.csv:2: column 'roll_deg'"), std::string::npos)
      << Message(huge.status());
  // Large but allowed jumps unwrap in one step to within 180 deg of the previous sample.
  auto big = ImuFromText("time_s,roll_deg,pitch_deg,yaw_deg\n0,0,0,0\n0.1,900000.5,0,0\n");
  ASSERT_TRUE(big.ok()) << Message(big.status());
  EXPECT_NEAR(big->angle_rad[0][1], 0.5 * util::kRadPerDeg, 1e-9);
}

TEST(TrackReader, HugeFrameNumbersAndTagIdsAreErrors) {
  TrackReadOptions o;
  const std::string head = "frame,time_s,tag_id,cx_px,cy_px\n";
  // Frames 0 and 1e12 used to fill 1e12 NaN frames (and 1e20 overflowed the cast).
  auto span = TrackFromText(head + "0,0,3,1,1\n1000000000000,1,3,1,1\n", o);
  ASSERT_FALSE(span.ok());
  EXPECT_NE(Message(span.status())
                .find("track.csv:3: tag 3 spans frames 0..1000000000000, more "
                      "than 1000000 frames"),
            std::string::npos)
      << Message(span.status());
  auto frame = TrackFromText(head + "1e20,0,3,1,1\n", o);
  ASSERT_FALSE(frame.ok());
  EXPECT_NE(Message(frame.status()).find("track.csv:2: column 'frame'"), std::string::npos)
      << Message(frame.status());
  auto id = TrackFromText(head + "0,0,1e30,1,1\n", o);
  ASSERT_FALSE(id.ok());
  EXPECT_NE(Message(id.status()).find("track.csv:2: column 'tag_id': expected an integer tag id"),
            std::string::npos)
      << Message(id.status());
}

TEST(Readers, MissingFileIsNotFound) {
  auto a = ReadImuLog("/nonexistent/x.csv");
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().code(), util::StatusCode::kNotFound);
  EXPECT_FALSE(ReadTrack("/nonexistent/y.csv").ok());
}

}  // namespace
}  // namespace fgc::analysis
