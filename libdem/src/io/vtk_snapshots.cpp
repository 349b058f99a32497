#include "dem/io/vtk_snapshots.h"

#include <fmt/compile.h>
#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <system_error>

#include "dem/core/error.h"
#include "dem/io/state_csv.h"

namespace dem {

namespace {
/// Writes to a temporary sibling and renames it over `path`, so a reader never sees half a file.
void write_file_whole(const std::filesystem::path& path, const fmt::memory_buffer& text) {
  std::filesystem::path temporary = path;
  temporary += ".tmp";
  std::FILE* file = std::fopen(temporary.c_str(), "w");
  if (file == nullptr)
    throw InputError(fmt::format("cannot open '{}' for writing: {}", temporary.string(), std::strerror(errno)));
  const bool written = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  const int write_errno = errno;
  const bool closed = std::fclose(file) == 0;
  if (!written || !closed)
    throw InputError(fmt::format("cannot write '{}': {}", temporary.string(), std::strerror(written ? errno : write_errno)));
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) throw InputError(fmt::format("cannot rename '{}' to '{}': {}", temporary.string(), path.string(), ec.message()));
}

// Each value formatted straight into the buffer by a format compiled once (FMT_COMPILE), with no
// string per vector (docs/performance-history.md, "Twenty-seventh session").
template <class WriteValue>
void data_array(fmt::memory_buffer& out, const char* type, const char* name, int components,
                const std::vector<std::uint32_t>& order, WriteValue write_value) {
  auto o = std::back_inserter(out);
  fmt::format_to(o, "        <DataArray type=\"{}\"{}{} format=\"ascii\">\n", type,
                 name ? fmt::format(" Name=\"{}\"", name) : "",
                 components > 1 ? fmt::format(" NumberOfComponents=\"{}\"", components) : "");
  for (const std::uint32_t i : order) write_value(o, i);
  fmt::format_to(o, "        </DataArray>\n");
}

template <class Scalar>
auto scalar_of(Scalar scalar) {
  return [scalar](auto o, std::uint32_t i) { fmt::format_to(o, FMT_COMPILE("{}\n"), scalar(i)); };
}

auto vec3_of(const std::vector<Vec3>& values) {
  return [&values](auto o, std::uint32_t i) {
    const Vec3& v = values[i];
    fmt::format_to(o, FMT_COMPILE("{} {} {}\n"), v.x(), v.y(), v.z());
  };
}
}  // namespace

void write_vtp(const std::filesystem::path& path, const ParticleStore& p, double time_s) {
  const std::vector<std::uint32_t> order = indices_by_id(p, false);
  const std::size_t n = order.size();
  fmt::memory_buffer out;
  // Room for a whole frame (about 110 B per ball in the mill's first frames, 206 B in its dense
  // bed), so that the buffer does not grow by doubling from 500 B, each time into fresh pages: a
  // frame of the dense bed took 10 ms instead of 32 ms (with room for 128 B per ball, still 32).
  out.reserve(256 * n + 2048);
  auto o = std::back_inserter(out);
  fmt::format_to(o,
                 "<?xml version=\"1.0\"?>\n"
                 "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                 "  <PolyData>\n"
                 "    <FieldData>\n"
                 "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{}</DataArray>\n"
                 "    </FieldData>\n"
                 "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
                 "NumberOfPolys=\"0\">\n"
                 "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n",
                 time_s, n, n);
  data_array(out, "Float64", "radius", 1, order, scalar_of([&](std::uint32_t i) { return p.radius_m[i]; }));
  data_array(out, "Float64", "velocity", 3, order, vec3_of(p.velocity_m_per_s));
  data_array(out, "Float64", "angular_velocity", 3, order, vec3_of(p.angular_velocity_rad_per_s));
  data_array(out, "Int64", "id", 1, order, scalar_of([&](std::uint32_t i) { return p.id[i]; }));
  data_array(out, "Int32", "material", 1, order, scalar_of([&](std::uint32_t i) { return p.material[i]; }));
  data_array(out, "UInt8", "prescribed", 1, order,
             scalar_of([&](std::uint32_t i) { return p.motion[i] == Motion::prescribed ? 1 : 0; }));
  fmt::format_to(o, "      </PointData>\n      <Points>\n");
  data_array(out, "Float64", nullptr, 3, order, vec3_of(p.position_m));
  // One vertex cell per point, so that ParaView's Points and Surface representations show them.
  fmt::format_to(o, "      </Points>\n      <Verts>\n");
  fmt::format_to(o, "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
  for (std::size_t k = 0; k < n; ++k) fmt::format_to(o, FMT_COMPILE("{}\n"), k);
  fmt::format_to(o, "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
  for (std::size_t k = 1; k <= n; ++k) fmt::format_to(o, FMT_COMPILE("{}\n"), k);
  fmt::format_to(o,
                 "        </DataArray>\n"
                 "      </Verts>\n"
                 "    </Piece>\n"
                 "  </PolyData>\n"
                 "</VTKFile>\n");
  write_file_whole(path, out);
}

VtkSnapshotSeries::VtkSnapshotSeries(std::filesystem::path directory, std::string name)
    : directory_(std::move(directory)), name_(std::move(name)) {
  if (name_.empty() || name_.find_first_of("/\\\"<>&") != std::string::npos)
    throw InputError(fmt::format("snapshot series name '{}' is empty or holds / \\ \" < > or &", name_));
  const std::filesystem::path frames = directory_ / name_;
  std::error_code ec;
  std::filesystem::create_directories(frames, ec);
  if (ec) throw InputError(fmt::format("cannot create snapshot folder '{}': {}", frames.string(), ec.message()));
  const std::string prefix = name_ + "_";
  for (const auto& entry : std::filesystem::directory_iterator(frames)) {
    const std::string file = entry.path().filename().string();
    if (entry.is_regular_file() && file.starts_with(prefix) && entry.path().extension() == ".vtp")
      std::filesystem::remove(entry.path());
  }
}

std::string VtkSnapshotSeries::frame_relative_path(std::size_t k) const {
  return fmt::format("{}/{}_{:06}.vtp", name_, name_, k);
}

std::filesystem::path VtkSnapshotSeries::write(const ParticleStore& particles, double time_s) {
  const std::filesystem::path frame = directory_ / frame_relative_path(times_s_.size());
  write_vtp(frame, particles, time_s);
  times_s_.push_back(time_s);
  write_collection();
  return frame;
}

void VtkSnapshotSeries::write_collection() const {
  fmt::memory_buffer out;
  auto o = std::back_inserter(out);
  fmt::format_to(o,
                 "<?xml version=\"1.0\"?>\n"
                 "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                 "  <Collection>\n");
  // Frame paths are relative to the .pvd, so the output folder can be moved as a whole.
  for (std::size_t k = 0; k < times_s_.size(); ++k)
    fmt::format_to(o, "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n", times_s_[k],
                   frame_relative_path(k));
  fmt::format_to(o, "  </Collection>\n</VTKFile>\n");
  write_file_whole(pvd_path(), out);
}

}  // namespace dem
