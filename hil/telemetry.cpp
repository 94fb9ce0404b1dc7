#include "hil/telemetry.h"

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/rotation.h"

namespace heli::hil {
namespace {

constexpr const char* kHeader =
    "t_s,x_true_m,y_true_m,h_true_m,psi_true_deg,theta_true_deg,phi_true_deg,"
    "vx_true_mps,vy_true_mps,vh_true_mps,"
    "x_est_m,y_est_m,h_est_m,psi_est_deg,vx_est_mps,vy_est_mps,est_image_t_s,"
    "features_tracked,features_used,nav_status,"
    "collective,lon_cyclic,lat_cyclic,pedal,radio_range_m,ahrs_phi_deg,ahrs_theta_deg,ahrs_psi_deg,"
    "rotor_speed_true_rad_s,rotor_power_true_kw,"
    "target_status,x_from_target_est_m,y_from_target_est_m,vx_target_est_mps,vy_target_est_mps,"
    "control_mode,flight_phase,x_model_m,y_model_m,h_model_m,psi_model_deg,phi_model_deg,theta_model_deg,"
    "x_true_at_image_m,y_true_at_image_m,h_true_at_image_m,psi_true_at_image_deg,sensor_faults,"
    "hpl_m,integrity,target_hpl_m,target_integrity\n";

}  // namespace

TelemetryWriter::TelemetryWriter(const std::string& path, double start_north_m, double start_east_m)
    : out_(path), start_north_m_(start_north_m), start_east_m_(start_east_m) {
  if (!out_) throw std::runtime_error(path + ": cannot open for writing");
  out_ << kHeader;
}

void TelemetryWriter::Write(const TelemetryRow& r) {
  const Euler321 e = Euler321FromQuat(r.truth.q_body_to_ned);
  const double psi_at_image = Euler321FromQuat(r.truth_at_image.q_body_to_ned).psi;
  static const control::PositionHoldState kNoController;
  const control::PositionHoldState& c = r.control ? *r.control : kNoController;
  char line[1024];
  const int n = std::snprintf(
      line, sizeof line,
      "%.3f,%.6f,%.6f,%.6f,%.5f,%.5f,%.5f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.5f,%.6f,%.6f,%.3f,%d,%d,%d,"
      "%.6f,%.6f,%.6f,%.6f,%.4f,%.5f,%.5f,%.5f,%.4f,%.3f,%d,%.6f,%.6f,%.6f,%.6f,%d,%d,%.6f,%.6f,%.6f,%.5f,%.5f,%.5f,"
      "%.6f,%.6f,%.6f,%.5f,%u,%.4f,%d,%.4f,%d\n",
      SecondsFromUs(r.t_us), r.truth.p_ned.x() - start_north_m_, r.truth.p_ned.y() - start_east_m_,
      -r.truth.p_ned.z(), Deg(e.psi), Deg(e.theta), Deg(e.phi), r.truth.v_ned.x(), r.truth.v_ned.y(),
      -r.truth.v_ned.z(), r.nav.p_ne.x() - start_north_m_, r.nav.p_ne.y() - start_east_m_, r.nav.height,
      Deg(r.nav.psi), r.nav.v_ne.x(), r.nav.v_ne.y(), SecondsFromUs(r.nav.t_us), r.nav.features_tracked,
      r.nav.features_used, static_cast<int>(r.nav.status), r.command.collective, r.command.lon_cyclic,
      r.command.lat_cyclic, r.command.pedal, r.altimeter.range, Deg(r.ahrs.phi), Deg(r.ahrs.theta),
      Deg(r.ahrs.psi), r.truth.rotor_omega, r.truth.rotor_power_w / 1000.0, static_cast<int>(r.nav.target.status),
      r.nav.target.p_ne_from_target.x(), r.nav.target.p_ne_from_target.y(), r.nav.target.v_target_ne.x(),
      r.nav.target.v_target_ne.y(), static_cast<int>(c.mode),
      static_cast<int>(c.phase.value_or(control::FlightPhase::kFlying)), c.model_p_ne.x() - start_north_m_,
      c.model_p_ne.y() - start_east_m_, c.inner.model[control::kHeave], Deg(c.inner.model[control::kYaw]),
      Deg(c.inner.model[control::kRoll]), Deg(c.inner.model[control::kPitch]),
      r.truth_at_image.p_ned.x() - start_north_m_, r.truth_at_image.p_ned.y() - start_east_m_,
      -r.truth_at_image.p_ned.z(), Deg(psi_at_image),
      static_cast<unsigned>(r.nav.sensor_faults | c.servo_faults),  // the vision sensor's and the servo monitor's
      r.nav.hpl_m, static_cast<int>(r.nav.integrity), r.nav.target.hpl_m, static_cast<int>(r.nav.target.integrity));
  out_.write(line, n);
}

FeatureLogWriter::FeatureLogWriter(const std::string& path) : out_(path) {
  if (!out_) throw std::runtime_error(path + ": cannot open for writing");
  out_ << "image_t_s,feature_id,status,predicted_u_px,predicted_v_px,measured_u_px,measured_v_px,peak,second_peak,nis,mean_nis\n";
}

void FeatureLogWriter::Write(TimeUs image_t_us, const std::vector<vision::FeatureReport>& reports) {
  static constexpr const char* kStatus[] = {"new", "tracked", "missed", "dropped", "recalled"};
  for (const vision::FeatureReport& r : reports) {
    char line[256];
    const int n = std::snprintf(line, sizeof line, "%.3f,%d,%s,%.3f,%.3f,%.3f,%.3f,%.4f,%.4f,%.3f,%.3f\n",
                                SecondsFromUs(image_t_us), r.id, kStatus[static_cast<int>(r.status)],
                                r.predicted_uv_px.x(), r.predicted_uv_px.y(), r.measured_uv_px.x(),
                                r.measured_uv_px.y(), r.peak, r.second_peak, r.nis, r.mean_nis);
    out_.write(line, n);
  }
}

EventLogWriter::EventLogWriter(const std::string& path) : out_(path) {
  if (!out_) throw std::runtime_error(path + ": cannot open for writing");
  out_ << "t_s,at_s,what\n";
}

void EventLogWriter::WriteNote(TimeUs t_us, double at_s, const std::string& what) {
  char head[64];
  const int n = std::snprintf(head, sizeof head, "%.3f,%.3f,", SecondsFromUs(t_us), at_s);
  out_.write(head, n);
  out_ << what << "\n";
}

void EventLogWriter::Write(TimeUs applied_us, const Event& e) {
  std::string what;
  auto add = [&what](const char* key, const std::string& value) {
    what.append(what.empty() ? "" : " ").append(key).append("=").append(value);
  };
  auto number = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return std::string(b);
  };
  if (e.north_m) add("north_m", number(*e.north_m));
  if (e.east_m) add("east_m", number(*e.east_m));
  if (e.altitude_m) add("altitude_m", number(*e.altitude_m));
  if (e.heading_deg) add("heading_deg", number(*e.heading_deg));
  if (e.follow_target) add("follow_target", *e.follow_target ? "true" : "false");
  if (e.offset_from_target_ne_m) {
    add("offset_from_target_ne_m", std::string("[").append(number(e.offset_from_target_ne_m->x())).append(" ")
                                       .append(number(e.offset_from_target_ne_m->y())).append("]"));
  }
  if (e.takeoff) add("takeoff", "true");
  if (e.land) add("land", "true");
  char head[64];
  const int n = std::snprintf(head, sizeof head, "%.3f,%.3f,", SecondsFromUs(applied_us), e.at_s);
  out_.write(head, n);
  out_ << what << "\n";
}

ObjectLogWriter::ObjectLogWriter(const std::string& path) : out_(path) {
  if (!out_) throw std::runtime_error(path + ": cannot open for writing");
  out_ << "image_t_s,parity,name,centre_u_px,centre_v_px,fully_in_view,partly_in_view\n";
}

void ObjectLogWriter::Write(TimeUs image_t_us, FieldParity parity, const std::vector<scenes::VisibleObject>& objects) {
  char line[256];
  for (const scenes::VisibleObject& o : objects) {
    const int n = std::snprintf(line, sizeof line, "%.4f,%d,%s,%.3f,%.3f,%d,%d\n", SecondsFromUs(image_t_us),
                                static_cast<int>(parity), o.name.c_str(), o.centre_px.x(), o.centre_px.y(),
                                o.fully_in_view ? 1 : 0, o.partly_in_view ? 1 : 0);
    out_.write(line, n);
  }
}

void WriteTextFile(const std::filesystem::path& path, const std::string& text) {
  std::error_code ec;  // the folder it names is made (a tool's --csv runs/trim.csv in a fresh clone)
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

std::map<std::string, std::vector<double>> ReadCsvColumns(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) throw std::runtime_error(path + ": cannot be read, or has no header");
  std::vector<std::string> names;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) names.push_back(line);
  std::map<std::string, std::vector<double>> columns;
  for (const std::string& n : names) columns[n];
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    for (size_t i = 0; i < names.size() && std::getline(ss, cell, ','); ++i) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      columns[names[i]].push_back(end != cell.c_str() ? v : std::numeric_limits<double>::quiet_NaN());
    }
  }
  return columns;
}

std::vector<size_t> EstimateRowsOf(const std::vector<double>& image_t, const std::vector<double>& used) {
  std::vector<size_t> rows;
  bool captured = false;
  for (size_t i = 0; i < image_t.size() && i < used.size(); ++i) {
    captured = captured || used[i] > 0;
    if (captured && (rows.empty() || image_t[i] != image_t[rows.back()])) rows.push_back(i);
  }
  return rows;
}

}  // namespace heli::hil
