// The hardware backends: Razer Hydra over hidapi, Polhemus Isotrak II and
// Fastrak over a POSIX serial port, and enumeration of what is connected.
// None of this can run without the devices; it is kept small and every
// failure becomes an Error(kDevice) saying what to check.
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "midimotion/capture/device.h"

#if defined(__unix__) || defined(__APPLE__)
#define MIDIMOTION_HAVE_TERMIOS 1
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>
#endif

#ifdef MIDIMOTION_HAVE_HIDAPI
#include <hidapi/hidapi.h>
#endif

namespace midimotion::capture {

namespace {

constexpr unsigned short kHydraVendor = 0x1532;
constexpr unsigned short kHydraProduct = 0x0300;

const char* kHidrawHint =
    "if the device is listed but cannot be opened, allow your user to read it: add a udev rule such "
    "as  SUBSYSTEM==\"hidraw\", ATTRS{idVendor}==\"1532\", ATTRS{idProduct}==\"0300\", "
    "MODE=\"0660\", TAG+=\"uaccess\"  to /etc/udev/rules.d/70-razer-hydra.rules, then run "
    "'sudo udevadm control --reload && sudo udevadm trigger' and plug the base in again";
const char* kTtyHint =
    "serial ports belong to the 'dialout' group (or 'uucp' on some systems): add your user to it "
    "('sudo usermod -aG dialout $USER') and log in again";

core::Error device_error(const std::string& path, const std::string& msg) {
  core::Location where;
  where.path = path;
  return core::Error(core::ErrorKind::kDevice, msg, where);
}

#ifdef MIDIMOTION_HAVE_HIDAPI
std::string narrow(const wchar_t* w) {
  std::string out;
  if (!w) return out;
  for (; *w; ++w) out.push_back(*w < 128 ? static_cast<char>(*w) : '?');
  return out;
}

// Feature report 0 on the control interface: switch the base from gamepad
// emulation to streaming motion reports (91 bytes including the report id).
std::vector<unsigned char> hydra_mode_report(bool motion) {
  std::vector<unsigned char> r(91, 0);
  r[6] = 0x01;
  r[8] = 0x04;
  r[9] = motion ? 0x03 : 0x00;
  r[89] = motion ? 0x06 : 0x05;
  return r;
}

class HydraDevice : public Device {
 public:
  HydraDevice(const std::string& path, std::shared_ptr<Clock> clock) : clock_(std::move(clock)) {
    if (hid_init() != 0) throw device_error(path, "hidapi could not start");
    std::string data_path = path, control_path;
    hid_device_info* list = hid_enumerate(kHydraVendor, kHydraProduct);
    for (hid_device_info* d = list; d; d = d->next) {
      if (d->interface_number == 0 && (path.empty() || path == d->path)) {
        if (data_path.empty()) data_path = d->path;
        info_.serial_number = narrow(d->serial_number);
      }
    }
    for (hid_device_info* d = list; d; d = d->next)
      if (d->interface_number == 1) control_path = d->path;
    hid_free_enumeration(list);
    if (data_path.empty())
      throw device_error(path, "no Razer Hydra (USB 1532:0300) is connected: plug in the base and try again");
    data_ = hid_open_path(data_path.c_str());
    if (!data_) throw device_error(data_path, std::string("cannot open the Hydra's data interface; ") + kHidrawHint);
    if (!control_path.empty()) control_ = hid_open_path(control_path.c_str());
    if (!control_) {
      hid_close(data_);
      data_ = nullptr;
      throw device_error(control_path.empty() ? data_path : control_path,
                         std::string("cannot open the Hydra's control interface (needed to switch it to "
                                     "motion mode); ") + kHidrawHint);
    }
    info_.kind = "hydra";
    info_.backend = "hid";
    info_.path = data_path;
    info_.name = "Razer Hydra";
    info_.nominal_rate_hz = 250.0;
    info_.sensors = 2;
    info_.has_sequence = true;
  }
  ~HydraDevice() override {
    stop();
    if (data_) hid_close(data_);
    if (control_) hid_close(control_);
  }
  const DeviceInfo& info() const override { return info_; }
  std::string message() const override { return message_; }

  void start() override {
    // Already streaming (left in motion mode)? Give it a moment first.
    unsigned char buf[64];
    const int first = hid_read_timeout(data_, buf, sizeof buf, 1000);
    if (first == static_cast<int>(HydraDecoder::kReportSize)) return;
    for (int attempt = 0; attempt < 3; ++attempt) {
      auto report = hydra_mode_report(true);
      if (hid_send_feature_report(control_, report.data(), report.size()) < 0)
        throw device_error(info_.path, "the Hydra refused the motion-mode feature report (" +
                                           narrow(hid_error(control_)) + ")");
      switched_ = true;
      const double until = clock_->now() + 5.0;
      while (clock_->now() < until) {
        const int n = hid_read_timeout(data_, buf, sizeof buf, 100);
        if (n < 0) throw device_error(info_.path, "the Hydra disconnected during the handshake");
        if (n == static_cast<int>(HydraDecoder::kReportSize)) return;
      }
    }
    throw device_error(info_.path,
                       "the Hydra did not start sending motion reports after three attempts: quit the Razer/"
                       "Sixense configuration software if it runs, unplug the base and plug it in again");
  }

  ReadStatus read(double timeout_s, std::vector<io::RawChunk>& out) override {
    unsigned char buf[128];
    int wait_ms = static_cast<int>(timeout_s * 1000);
    for (int k = 0; k < 32; ++k) {
      const int n = hid_read_timeout(data_, buf, sizeof buf, wait_ms);
      if (n < 0) {
        message_ = "the Hydra was unplugged or stopped answering (" + narrow(hid_error(data_)) + ")";
        return ReadStatus::kDisconnected;
      }
      if (n == 0) break;
      out.push_back({clock_->now(), io::RawChunk::kBytes, std::vector<std::uint8_t>(buf, buf + n)});
      wait_ms = 0;  // drain what is queued, then return
    }
    return ReadStatus::kOk;
  }

  void stop() override {
    if (switched_ && control_) {
      auto report = hydra_mode_report(false);  // back to gamepad mode, as we found it
      hid_send_feature_report(control_, report.data(), report.size());
      switched_ = false;
    }
  }

 private:
  std::shared_ptr<Clock> clock_;
  DeviceInfo info_;
  hid_device* data_ = nullptr;
  hid_device* control_ = nullptr;
  bool switched_ = false;
  std::string message_;
};
#endif

#ifdef MIDIMOTION_HAVE_TERMIOS
speed_t baud_constant(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    default: return 0;
  }
}

class PolhemusDevice : public Device {
 public:
  PolhemusDevice(const std::string& kind, const std::string& path, const SerialOptions& o,
                 std::shared_ptr<Clock> clock)
      : clock_(std::move(clock)), options_(o) {
    if (kind != "isotrak2" && kind != "fastrak") {
      core::Location where;
      where.field = "kind";
      throw core::Error(core::ErrorKind::kInvalidArgument, "a serial Polhemus is 'isotrak2' or 'fastrak'", where);
    }
    const speed_t speed = baud_constant(o.baud);
    if (!speed) {
      core::Location where;
      where.field = "baud";
      throw core::Error(core::ErrorKind::kInvalidArgument, "must be 9600, 19200, 38400, 57600 or 115200", where);
    }
    if (o.sensors < 1 || o.sensors > (kind == "isotrak2" ? 2 : 4)) {
      core::Location where;
      where.field = "sensors";
      throw core::Error(core::ErrorKind::kInvalidArgument, "must be 1..2 (Isotrak II) or 1..4 (Fastrak)", where);
    }
    fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd_ < 0) {
      const int e = errno;
      throw device_error(path, std::string("cannot open the serial port: ") + std::strerror(e) +
                                   (e == EACCES ? std::string("; ") + kTtyHint : std::string()));
    }
    termios tio{};
    if (tcgetattr(fd_, &tio) != 0) {
      ::close(fd_);
      fd_ = -1;
      throw device_error(path, "this is not a serial port (tcgetattr failed)");
    }
    cfmakeraw(&tio);
    tio.c_cflag |= CLOCAL | CREAD;
    tio.c_cflag &= ~(CSTOPB | PARENB);
    tio.c_cflag = (tio.c_cflag & ~CSIZE) | CS8;
    cfsetispeed(&tio, speed);
    cfsetospeed(&tio, speed);
    tio.c_cc[VMIN] = 0;
    tio.c_cc[VTIME] = 0;
    if (tcsetattr(fd_, TCSANOW, &tio) != 0) {
      ::close(fd_);
      fd_ = -1;
      throw device_error(path, "cannot configure the serial port");
    }
    info_.kind = kind;
    info_.backend = "serial";
    info_.path = path;
    info_.name = kind == "isotrak2" ? "Polhemus Isotrak II" : "Polhemus Fastrak";
    info_.sensors = o.sensors;
    info_.nominal_rate_hz = make_decoder()->nominal_rate_hz(o.sensors);
    info_.has_sequence = false;
  }
  ~PolhemusDevice() override {
    stop();
    if (fd_ >= 0) ::close(fd_);
  }
  const DeviceInfo& info() const override { return info_; }
  std::string message() const override { return message_; }

  void start() override {
    // Stop any stream, clear what it sent, then: metric units, output list
    // (position + quaternion), binary records, continuous mode.
    send("c");
    clock_->sleep_until(clock_->now() + 0.2);
    tcflush(fd_, TCIFLUSH);
    send("u");
    if (info_.kind == "isotrak2") {
      send("O2,11\r");
    } else {
      for (int s = 1; s <= options_.sensors; ++s) send("O" + std::to_string(s) + ",2,11\r");
    }
    send("f");
    clock_->sleep_until(clock_->now() + 0.1);
    tcflush(fd_, TCIFLUSH);
    send("C");
    // The first bytes must arrive within a second or the unit is not there.
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 1500) <= 0)
      throw device_error(info_.path, "no data from the " + info_.name +
                                         " after the start commands: check that it is switched on, the "
                                         "cable, and that its baud rate switches match " +
                                         std::to_string(options_.baud));
    streaming_ = true;
  }

  ReadStatus read(double timeout_s, std::vector<io::RawChunk>& out) override {
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(timeout_s * 1000));
    if (r < 0 && errno != EINTR) {
      message_ = std::string("serial port error: ") + std::strerror(errno);
      return ReadStatus::kDisconnected;
    }
    if (r > 0 && (p.revents & (POLLERR | POLLHUP | POLLNVAL))) {
      message_ = "the serial port was unplugged";
      return ReadStatus::kDisconnected;
    }
    if (r > 0) {
      std::uint8_t buf[4096];
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n < 0 && errno != EAGAIN && errno != EINTR) {
        message_ = std::string("serial port read failed: ") + std::strerror(errno);
        return ReadStatus::kDisconnected;
      }
      if (n > 0) out.push_back({clock_->now(), io::RawChunk::kBytes, std::vector<std::uint8_t>(buf, buf + n)});
      silent_since_ = clock_->now();
    } else if (streaming_ && clock_->now() - silent_since_ > 2.0) {
      message_ = "the " + info_.name + " stopped sending for 2 s (switched off or cable pulled?)";
      return ReadStatus::kDisconnected;
    }
    return ReadStatus::kOk;
  }

  void stop() override {
    if (streaming_ && fd_ >= 0) send("c");
    streaming_ = false;
  }

 private:
  void send(const std::string& s) {
    if (::write(fd_, s.data(), s.size()) != static_cast<ssize_t>(s.size()))
      throw device_error(info_.path, "writing the command '" + s.substr(0, 1) + "' to the serial port failed");
    tcdrain(fd_);
  }
  std::shared_ptr<Clock> clock_;
  SerialOptions options_;
  DeviceInfo info_;
  int fd_ = -1;
  bool streaming_ = false;
  double silent_since_ = 0.0;
  std::string message_;
};
#endif

}  // namespace

bool hidapi_available() {
#ifdef MIDIMOTION_HAVE_HIDAPI
  return true;
#else
  return false;
#endif
}

std::unique_ptr<Device> open_hydra(const std::string& path, std::shared_ptr<Clock> clock) {
#ifdef MIDIMOTION_HAVE_HIDAPI
  return std::make_unique<HydraDevice>(path, clock ? std::move(clock) : steady_clock());
#else
  (void)path;
  (void)clock;
  throw core::Error(core::ErrorKind::kUnsupported,
                    "this build has no hidapi, so it cannot read a Razer Hydra (install libhidapi-dev and rebuild)");
#endif
}

std::unique_ptr<Device> open_polhemus(const std::string& kind, const std::string& tty_path,
                                      const SerialOptions& options, std::shared_ptr<Clock> clock) {
#ifdef MIDIMOTION_HAVE_TERMIOS
  return std::make_unique<PolhemusDevice>(kind, tty_path, options, clock ? std::move(clock) : steady_clock());
#else
  (void)kind;
  (void)options;
  (void)clock;
  throw device_error(tty_path, "serial ports are only supported on POSIX systems in this build");
#endif
}

Enumeration enumerate_devices() {
  Enumeration e;
  std::string notes;
#ifdef MIDIMOTION_HAVE_HIDAPI
  if (hid_init() == 0) {
    hid_device_info* list = hid_enumerate(kHydraVendor, kHydraProduct);
    for (hid_device_info* d = list; d; d = d->next) {
      if (d->interface_number != 0) continue;
      DeviceInfo info;
      info.kind = "hydra";
      info.backend = "hid";
      info.path = d->path;
      info.name = "Razer Hydra";
      info.serial_number = narrow(d->serial_number);
      info.nominal_rate_hz = 250.0;
      info.has_sequence = true;
#ifdef MIDIMOTION_HAVE_TERMIOS
      info.accessible = ::access(d->path, R_OK | W_OK) == 0 || std::string(d->path).rfind("/dev/", 0) != 0;
#endif
      if (!info.accessible) info.hint = kHidrawHint;
      e.devices.push_back(info);
    }
    hid_free_enumeration(list);
  }
#else
  notes += "this build has no hidapi, so a Razer Hydra cannot be found. ";
#endif
#ifdef MIDIMOTION_HAVE_TERMIOS
  namespace fs = std::filesystem;
  std::vector<std::string> ttys;
  std::error_code ec;
  if (fs::is_directory("/dev/serial/by-id", ec))
    for (const auto& entry : fs::directory_iterator("/dev/serial/by-id", ec)) ttys.push_back(entry.path().string());
  if (ttys.empty() && fs::is_directory("/dev", ec))
    for (const auto& entry : fs::directory_iterator("/dev", ec)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("ttyUSB", 0) == 0 || name.rfind("ttyACM", 0) == 0 || name.rfind("cu.usbserial", 0) == 0)
        ttys.push_back(entry.path().string());
    }
  std::sort(ttys.begin(), ttys.end());
  for (const auto& t : ttys) {
    DeviceInfo info;
    info.kind = "isotrak2";  // or fastrak: a serial port cannot say which unit is behind it
    info.backend = "serial";
    info.path = t;
    info.name = "serial port (a Polhemus Isotrak II or Fastrak may be on it)";
    info.nominal_rate_hz = 0.0;
    info.accessible = ::access(t.c_str(), R_OK | W_OK) == 0;
    if (!info.accessible) info.hint = kTtyHint;
    e.devices.push_back(info);
  }
#endif
  if (e.devices.empty()) {
    e.message = "no tracker found: no Razer Hydra on USB and no USB serial port. " + notes +
                "Plug the device in (a Polhemus on a built-in port can be opened by its path, e.g. "
                "/dev/ttyS0), or use the fake device or a raw recording to try things out. If a device is "
                "plugged in but not listed, check its permissions: " + kHidrawHint + "; " + kTtyHint + ".";
  } else {
    int blocked = 0;
    for (const auto& d : e.devices) blocked += d.accessible ? 0 : 1;
    e.message = std::to_string(e.devices.size()) + " device(s) found" +
                (blocked ? ", " + std::to_string(blocked) + " not accessible to this user (see their hints)"
                         : std::string()) + ". " + notes;
  }
  return e;
}

}  // namespace midimotion::capture
