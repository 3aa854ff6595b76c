// Decoders and encoders of the ROS messages in messages.hpp, field by field in definition order.
#include "formats/rosbag/messages.hpp"

#include <fmt/format.h>

namespace texgrid::formats::rosbag {
namespace {

Header read_header(WireReader& in, Wire wire) {
  Header h;
  if (wire == Wire::kRos1) in.u32();  // seq
  const std::int64_t sec = wire == Wire::kRos1 ? std::int64_t(in.u32()) : std::int64_t(in.i32());
  const std::uint32_t nsec = in.u32();
  if (in.ok() && nsec >= 1000000000u) in.fail(fmt::format("header stamp nanoseconds {} >= 1e9", nsec));
  h.stamp_ns = sec * 1000000000 + nsec;
  h.frame_id = in.string();
  return h;
}

void write_header(WireWriter& out, const Header& h, Wire wire) {
  if (wire == Wire::kRos1) out.u32(0);
  const std::int64_t sec = h.stamp_ns >= 0 ? h.stamp_ns / 1000000000 : -((-h.stamp_ns + 999999999) / 1000000000);
  out.i32(static_cast<std::int32_t>(sec));
  out.u32(static_cast<std::uint32_t>(h.stamp_ns - sec * 1000000000));
  out.string(h.frame_id);
}

Vector3 read_vector3(WireReader& in) { return {in.f64(), in.f64(), in.f64()}; }
Quaternion read_quaternion(WireReader& in) {
  Quaternion q;
  q.x = in.f64(), q.y = in.f64(), q.z = in.f64(), q.w = in.f64();
  return q;
}
PoseMsg read_pose(WireReader& in) {
  PoseMsg p;
  p.position = read_vector3(in);
  p.orientation = read_quaternion(in);
  return p;
}
void write_vector3(WireWriter& out, const Vector3& v) { out.f64(v.x), out.f64(v.y), out.f64(v.z); }
void write_quaternion(WireWriter& out, const Quaternion& q) { out.f64(q.x), out.f64(q.y), out.f64(q.z), out.f64(q.w); }
void write_pose(WireWriter& out, const PoseMsg& p) { write_vector3(out, p.position), write_quaternion(out, p.orientation); }

template <class T>
Result<T> finish(const WireReader& in, T value, const char* type) {
  if (!in.ok()) return BadInput(fmt::format("{}: {}", type, in.error()));
  return value;
}

}  // namespace

std::string canonical_type(const std::string& type) {
  const auto slash = type.find("/msg/");
  return slash == std::string::npos ? type : type.substr(0, slash) + "/" + type.substr(slash + 5);
}

Result<LaserScanMsg> decode_laser_scan(std::span<const std::uint8_t> data, Wire wire) {
  WireReader in(data, wire);
  LaserScanMsg m;
  m.header = read_header(in, wire);
  m.angle_min = in.f32(), m.angle_max = in.f32(), m.angle_increment = in.f32();
  m.time_increment = in.f32(), m.scan_time = in.f32();
  m.range_min = in.f32(), m.range_max = in.f32();
  m.ranges = in.f32_sequence();
  m.intensities = in.f32_sequence();
  return finish(in, std::move(m), "sensor_msgs/LaserScan");
}

Result<OdometryMsg> decode_odometry(std::span<const std::uint8_t> data, Wire wire) {
  WireReader in(data, wire);
  OdometryMsg m;
  m.header = read_header(in, wire);
  m.child_frame_id = in.string();
  m.pose = read_pose(in);
  in.f64_array(m.pose_covariance.data(), 36);
  m.linear = read_vector3(in);
  m.angular = read_vector3(in);
  std::array<double, 36> twist_covariance{};
  in.f64_array(twist_covariance.data(), 36);
  return finish(in, std::move(m), "nav_msgs/Odometry");
}

Result<std::vector<TransformStampedMsg>> decode_tf_message(std::span<const std::uint8_t> data, Wire wire) {
  WireReader in(data, wire);
  // a TransformStamped takes at least 4 (stamp) + 4 + 4 (two empty strings) + 56 bytes
  const std::uint32_t n = in.sequence_length(68);
  std::vector<TransformStampedMsg> transforms(in.ok() ? n : 0);
  for (auto& t : transforms) {
    t.header = read_header(in, wire);
    t.child_frame_id = in.string();
    t.translation = read_vector3(in);
    t.rotation = read_quaternion(in);
  }
  return finish(in, std::move(transforms), "tf2_msgs/TFMessage");
}

Result<ImageMsg> decode_image(std::span<const std::uint8_t> data, Wire wire) {
  WireReader in(data, wire);
  ImageMsg m;
  m.header = read_header(in, wire);
  m.height = in.u32(), m.width = in.u32();
  m.encoding = in.string();
  m.is_bigendian = in.u8();
  m.step = in.u32();
  m.data = in.u8_sequence();
  if (in.ok() && std::uint64_t(m.step) * m.height > m.data.size())
    in.fail(fmt::format("step {} x height {} exceeds the {} data bytes", m.step, m.height, m.data.size()));
  return finish(in, std::move(m), "sensor_msgs/Image");
}

Result<CompressedImageMsg> decode_compressed_image(std::span<const std::uint8_t> data, Wire wire) {
  WireReader in(data, wire);
  CompressedImageMsg m;
  m.header = read_header(in, wire);
  m.format = in.string();
  m.data = in.u8_sequence();
  return finish(in, std::move(m), "sensor_msgs/CompressedImage");
}

Result<CameraInfoMsg> decode_camera_info(std::span<const std::uint8_t> data, Wire wire) {
  WireReader in(data, wire);
  CameraInfoMsg m;
  m.header = read_header(in, wire);
  m.height = in.u32(), m.width = in.u32();
  m.distortion_model = in.string();
  m.d = in.f64_sequence();
  in.f64_array(m.k.data(), 9);
  in.f64_array(m.r.data(), 9);
  in.f64_array(m.p.data(), 12);
  in.u32(), in.u32();                            // binning
  in.u32(), in.u32(), in.u32(), in.u32(), in.u8();  // roi
  return finish(in, std::move(m), "sensor_msgs/CameraInfo");
}

Result<PoseStampedMsg> decode_pose_stamped(std::span<const std::uint8_t> data, Wire wire, bool with_covariance) {
  WireReader in(data, wire);
  PoseStampedMsg m;
  m.header = read_header(in, wire);
  m.pose = read_pose(in);
  if (with_covariance) in.f64_array(m.covariance.data(), 36);
  return finish(in, std::move(m), with_covariance ? "geometry_msgs/PoseWithCovarianceStamped" : "geometry_msgs/PoseStamped");
}

std::vector<std::uint8_t> encode_laser_scan(const LaserScanMsg& m, Wire wire) {
  WireWriter out(wire);
  write_header(out, m.header, wire);
  for (float v : {m.angle_min, m.angle_max, m.angle_increment, m.time_increment, m.scan_time, m.range_min, m.range_max})
    out.f32(v);
  for (const auto* seq : {&m.ranges, &m.intensities}) {
    out.sequence_length(seq->size());
    for (float v : *seq) out.f32(v);
  }
  return out.bytes();
}

std::vector<std::uint8_t> encode_odometry(const OdometryMsg& m, Wire wire) {
  WireWriter out(wire);
  write_header(out, m.header, wire);
  out.string(m.child_frame_id);
  write_pose(out, m.pose);
  out.f64_array(m.pose_covariance.data(), 36);
  write_vector3(out, m.linear);
  write_vector3(out, m.angular);
  const std::array<double, 36> twist_covariance{};
  out.f64_array(twist_covariance.data(), 36);
  return out.bytes();
}

std::vector<std::uint8_t> encode_tf_message(const std::vector<TransformStampedMsg>& m, Wire wire) {
  WireWriter out(wire);
  out.sequence_length(m.size());
  for (const auto& t : m) {
    write_header(out, t.header, wire);
    out.string(t.child_frame_id);
    write_vector3(out, t.translation);
    write_quaternion(out, t.rotation);
  }
  return out.bytes();
}

std::vector<std::uint8_t> encode_pose_stamped(const PoseStampedMsg& m, Wire wire, bool with_covariance) {
  WireWriter out(wire);
  write_header(out, m.header, wire);
  write_pose(out, m.pose);
  if (with_covariance) out.f64_array(m.covariance.data(), 36);
  return out.bytes();
}

std::vector<std::uint8_t> encode_pose_array(const PoseArrayMsg& m, Wire wire) {
  WireWriter out(wire);
  write_header(out, m.header, wire);
  out.sequence_length(m.poses.size());
  for (const auto& p : m.poses) write_pose(out, p);
  return out.bytes();
}

std::vector<std::uint8_t> encode_image(const ImageMsg& m, Wire wire) {
  WireWriter out(wire);
  write_header(out, m.header, wire);
  out.u32(m.height), out.u32(m.width);
  out.string(m.encoding);
  out.u8(m.is_bigendian);
  out.u32(m.step);
  out.sequence_length(m.data.size());
  for (std::uint8_t b : m.data) out.u8(b);
  return out.bytes();
}

std::vector<std::uint8_t> encode_camera_info(const CameraInfoMsg& m, Wire wire) {
  WireWriter out(wire);
  write_header(out, m.header, wire);
  out.u32(m.height), out.u32(m.width);
  out.string(m.distortion_model);
  out.sequence_length(m.d.size());
  out.f64_array(m.d.data(), m.d.size());
  out.f64_array(m.k.data(), 9);
  out.f64_array(m.r.data(), 9);
  out.f64_array(m.p.data(), 12);
  for (int i = 0; i < 6; ++i) out.u32(0);  // binning x, y; roi x, y, height, width
  out.u8(0);                               // roi.do_rectify
  return out.bytes();
}

}  // namespace texgrid::formats::rosbag
