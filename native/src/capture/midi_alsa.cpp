// The ALSA sequencer backend of MIDI input (see midi_input.h).
#include "midimotion/capture/midi_input.h"

#ifdef MIDIMOTION_HAVE_ALSA
#include <alsa/asoundlib.h>
#include <poll.h>

#include <cerrno>
#include <cmath>
#include <mutex>
#endif

namespace midimotion::capture {

namespace {

core::Error device_error(const std::string& port, const std::string& msg,
                         core::ErrorKind kind = core::ErrorKind::kDevice) {
  core::Location where;
  where.path = port;
  where.field = "port";
  return core::Error(kind, msg, where);
}

}  // namespace

#ifndef MIDIMOTION_HAVE_ALSA

bool alsa_midi_available() { return false; }

Enumeration enumerate_midi_inputs() {
  Enumeration e;
  e.message = "this build has no ALSA MIDI input (configure with libasound2-dev installed)";
  return e;
}

std::unique_ptr<Device> open_alsa_midi(const std::string& port, std::shared_ptr<Clock>) {
  throw device_error(port, "this build has no ALSA MIDI input (install libasound2-dev and build again)",
                     core::ErrorKind::kUnsupported);
}

#else

namespace {

// ALSA prints its own errors to stderr unless told otherwise; native code never prints.
void silent_alsa_errors(const char*, int, const char*, int, const char*, ...) {}

std::string open_failure(int err) {
  std::string why = std::string("the ALSA sequencer cannot be opened (") + snd_strerror(err) + ")";
  if (err == -ENOENT)
    why += ": /dev/snd/seq does not exist. Load the sequencer kernel module (sudo modprobe snd-seq), or in a "
           "container or VM give it the host's sound devices (/dev/snd)";
  else if (err == -EACCES || err == -EPERM)
    why += ": no permission for /dev/snd/seq. Add yourself to the 'audio' group (sudo usermod -aG audio $USER) "
           "and log in again";
  return why;
}

// Opens a sequencer handle or returns the error code (never prints).
int open_sequencer(snd_seq_t** seq, int mode) {
  static std::once_flag once;
  std::call_once(once, [] { snd_lib_error_set_handler(silent_alsa_errors); });
  return snd_seq_open(seq, "default", mode, SND_SEQ_NONBLOCK);
}

// Readable ports of other clients (not the system client, not ourselves).
std::vector<DeviceInfo> readable_ports(snd_seq_t* seq) {
  std::vector<DeviceInfo> out;
  snd_seq_client_info_t* client;
  snd_seq_port_info_t* port;
  snd_seq_client_info_alloca(&client);
  snd_seq_port_info_alloca(&port);
  const int self = snd_seq_client_id(seq);
  snd_seq_client_info_set_client(client, -1);
  while (snd_seq_query_next_client(seq, client) >= 0) {
    const int id = snd_seq_client_info_get_client(client);
    if (id == SND_SEQ_CLIENT_SYSTEM || id == self) continue;
    snd_seq_port_info_set_client(port, id);
    snd_seq_port_info_set_port(port, -1);
    while (snd_seq_query_next_port(seq, port) >= 0) {
      const unsigned caps = snd_seq_port_info_get_capability(port);
      const unsigned want = SND_SEQ_PORT_CAP_READ | SND_SEQ_PORT_CAP_SUBS_READ;
      if ((caps & want) != want || (caps & SND_SEQ_PORT_CAP_NO_EXPORT)) continue;
      DeviceInfo d;
      d.kind = "midi";
      d.backend = "alsa";
      d.path = std::to_string(id) + ":" + std::to_string(snd_seq_port_info_get_port(port));
      d.name = std::string(snd_seq_client_info_get_name(client)) + ": " + snd_seq_port_info_get_name(port);
      d.sensors = 1;
      out.push_back(d);
    }
  }
  return out;
}

class AlsaMidiDevice : public Device {
 public:
  AlsaMidiDevice(const std::string& port, std::shared_ptr<Clock> clock) : clock_(std::move(clock)) {
    const int err = open_sequencer(&seq_, SND_SEQ_OPEN_INPUT);
    if (err < 0) throw device_error(port, open_failure(err));
    try {
      resolve(port);
      snd_seq_set_client_name(seq_, "MIDI Motion");
      own_port_ = snd_seq_create_simple_port(seq_, "input", SND_SEQ_PORT_CAP_WRITE | SND_SEQ_PORT_CAP_SUBS_WRITE,
                                             SND_SEQ_PORT_TYPE_MIDI_GENERIC | SND_SEQ_PORT_TYPE_APPLICATION);
      if (own_port_ < 0) throw device_error(port, std::string("cannot create a port: ") + snd_strerror(own_port_));
      if (snd_midi_event_new(256, &parser_) < 0) throw device_error(port, "out of memory for the MIDI parser");
      snd_midi_event_no_status(parser_, 1);  // every message with its status byte
    } catch (...) {
      close();
      throw;
    }
  }
  ~AlsaMidiDevice() override { close(); }

  const DeviceInfo& info() const override { return info_; }

  void start() override {
    int err = snd_seq_connect_from(seq_, own_port_, source_.client, source_.port);
    if (err < 0)
      throw device_error(info_.path, "cannot subscribe to " + info_.name + ": " + snd_strerror(err));
    // The system announce port tells us when the source's client or port goes away.
    snd_seq_connect_from(seq_, own_port_, SND_SEQ_CLIENT_SYSTEM, SND_SEQ_PORT_SYSTEM_ANNOUNCE);
    connected_ = true;
  }

  void stop() override {
    if (connected_ && seq_) {
      snd_seq_disconnect_from(seq_, own_port_, source_.client, source_.port);
      snd_seq_disconnect_from(seq_, own_port_, SND_SEQ_CLIENT_SYSTEM, SND_SEQ_PORT_SYSTEM_ANNOUNCE);
    }
    connected_ = false;
  }

  std::string message() const override { return message_; }

  ReadStatus read(double timeout_s, std::vector<io::RawChunk>& out) override {
    if (!connected_) {
      message_ = "the ALSA input was not started";
      return ReadStatus::kDisconnected;
    }
    const int n = snd_seq_poll_descriptors_count(seq_, POLLIN);
    if (n <= 0) {
      message_ = "the ALSA sequencer gave no descriptor to wait on";
      return ReadStatus::kDisconnected;
    }
    std::vector<pollfd> fds(static_cast<std::size_t>(n));
    snd_seq_poll_descriptors(seq_, fds.data(), static_cast<unsigned>(fds.size()), POLLIN);
    const int ms = static_cast<int>(std::ceil(std::max(0.0, timeout_s) * 1000.0));
    if (poll(fds.data(), fds.size(), ms) < 0 && errno != EINTR) {
      message_ = std::string("polling the ALSA sequencer failed: ") + snd_strerror(-errno);
      return ReadStatus::kDisconnected;
    }
    while (true) {
      snd_seq_event_t* ev = nullptr;
      const int r = snd_seq_event_input(seq_, &ev);
      if (r == -EAGAIN) return ReadStatus::kOk;
      if (r == -ENOSPC) {  // the kernel's queue overflowed: events were lost
        const std::string text = "overrun: the sequencer dropped events";
        out.push_back({clock_->now(), io::RawChunk::kEvent, std::vector<std::uint8_t>(text.begin(), text.end())});
        continue;
      }
      if (r < 0) {
        message_ = std::string("reading the ALSA sequencer failed: ") + snd_strerror(r);
        return ReadStatus::kDisconnected;
      }
      if (ev == nullptr) continue;
      if (source_gone(*ev)) {
        message_ = info_.name + " (" + info_.path + ") went away";
        return ReadStatus::kDisconnected;
      }
      unsigned char buf[256];
      const long len = snd_midi_event_decode(parser_, buf, sizeof buf, ev);
      if (len > 0) out.push_back({clock_->now(), io::RawChunk::kBytes, std::vector<std::uint8_t>(buf, buf + len)});
    }
  }

 private:
  void resolve(const std::string& port) {
    std::string wanted = port;
    if (wanted.empty()) {
      const auto ports = readable_ports(seq_);
      if (ports.empty()) throw device_error(port, "the ALSA sequencer has no readable MIDI port: connect a keyboard");
      wanted = ports.front().path;
    }
    if (snd_seq_parse_address(seq_, &source_, wanted.c_str()) < 0)
      throw device_error(port, "no ALSA sequencer port '" + wanted + "' (list them with enumerate_midi_inputs)");
    info_.kind = "midi";
    info_.backend = "alsa";
    info_.path = std::to_string(source_.client) + ":" + std::to_string(source_.port);
    info_.name = wanted;
    info_.sensors = 1;
    for (const auto& d : readable_ports(seq_))
      if (d.path == info_.path) info_.name = d.name;
  }

  bool source_gone(const snd_seq_event_t& ev) const {
    switch (ev.type) {
      case SND_SEQ_EVENT_CLIENT_EXIT:
        return ev.data.addr.client == source_.client;
      case SND_SEQ_EVENT_PORT_EXIT:
        return ev.data.addr.client == source_.client && ev.data.addr.port == source_.port;
      case SND_SEQ_EVENT_PORT_UNSUBSCRIBED:
        return ev.data.connect.sender.client == source_.client && ev.data.connect.sender.port == source_.port;
      default:
        return false;
    }
  }

  void close() {
    stop();
    if (parser_) snd_midi_event_free(parser_);
    parser_ = nullptr;
    if (seq_) snd_seq_close(seq_);
    seq_ = nullptr;
  }

  std::shared_ptr<Clock> clock_;
  DeviceInfo info_;
  snd_seq_t* seq_ = nullptr;
  snd_midi_event_t* parser_ = nullptr;
  snd_seq_addr_t source_{};
  int own_port_ = -1;
  bool connected_ = false;
  std::string message_;
};

}  // namespace

bool alsa_midi_available() { return true; }

Enumeration enumerate_midi_inputs() {
  Enumeration e;
  snd_seq_t* seq = nullptr;
  const int err = open_sequencer(&seq, SND_SEQ_OPEN_INPUT);
  if (err < 0) {
    e.message = open_failure(err);
    return e;
  }
  e.devices = readable_ports(seq);
  snd_seq_close(seq);
  e.message = e.devices.empty() ? "the ALSA sequencer has no readable MIDI port: connect a keyboard"
                                : std::to_string(e.devices.size()) + " MIDI input port(s) found";
  return e;
}

std::unique_ptr<Device> open_alsa_midi(const std::string& port, std::shared_ptr<Clock> clock) {
  return std::make_unique<AlsaMidiDevice>(port, std::move(clock));
}

#endif

}  // namespace midimotion::capture
