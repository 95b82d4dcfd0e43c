// Internal to src/capture: what the devices without hardware (fake_device.cpp,
// midi_devices.cpp) and the two recorders (recorder.cpp, midi_recorder.cpp)
// share. Not installed; nothing outside src/capture includes it.
#pragma once

#include <atomic>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

#include "midimotion/capture/device.h"
#include "midimotion/core/error.h"

namespace midimotion::capture::internal {

// An InvalidArgument error naming `field`.
inline core::Error invalid(const std::string& field, const std::string& msg) {
  return core::field_error(core::ErrorKind::kInvalidArgument, field, msg);
}

// A device played from a script or a recording against a clock: its info,
// the clock time of start(), whether it was started, the reason it stopped.
// Subclasses fill info_ in their constructor and rewind in rewind().
class ClockedDevice : public Device {
 public:
  const DeviceInfo& info() const override { return info_; }
  void start() override {
    start_ = clock_->now();
    rewind();
    started_ = true;
  }
  void stop() override { started_ = false; }
  std::string message() const override { return message_; }

 protected:
  explicit ClockedDevice(std::shared_ptr<Clock> clock) : clock_(std::move(clock)) {}
  virtual void rewind() = 0;

  // True (with the message "<what> was not started") before start(): read()
  // then reports kDisconnected.
  bool not_started(const char* what) {
    if (started_) return false;
    message_ = std::string(what) + " was not started";
    return true;
  }

  std::shared_ptr<Clock> clock_;
  DeviceInfo info_;
  double start_ = 0.0;  // clock seconds at start()
  bool started_ = false;
  std::string message_;
};

// A device that plays a raw recording (validated here): the recording, the
// replay options and the index of the next chunk, rewound by start().
class RecordingPlayer : public ClockedDevice {
 protected:
  RecordingPlayer(io::RawRecording rec, ReplayOptions o, std::shared_ptr<Clock> clock)
      : ClockedDevice(std::move(clock)), rec_(std::move(rec)), o_(o) {
    rec_.validate();
  }
  void rewind() override { next_ = 0; }

  io::RawRecording rec_;
  ReplayOptions o_;
  std::size_t next_ = 0;
};

// True when `c` is a recording's "disconnected..." event; `message` then
// says so (the replay reports kDisconnected there).
inline bool is_disconnection(const io::RawChunk& c, std::string& message) {
  if (c.kind != io::RawChunk::kEvent) return false;
  const std::string text(c.bytes.begin(), c.bytes.end());
  if (text.rfind("disconnected", 0) != 0) return false;
  message = "the recording ends with the device disconnecting (" + text + ")";
  return true;
}

// The reading thread of a recorder: its state, the flags and the thread.
// start(): the device starts first, then the state is "running" with no
// message and `run` goes on a new thread (a running thread is left alone).
struct ReaderThread {
  std::thread& thread;
  std::atomic<bool>& running;
  std::atomic<bool>& stop_requested;
  std::mutex& mutex;
  std::string& state;
  std::string& message;

  template <typename Run>
  void start(Device& device, Run run) {
    if (running.load()) return;
    if (thread.joinable()) thread.join();
    device.start();
    {
      std::lock_guard<std::mutex> lock(mutex);
      state = "running";
      message.clear();
    }
    stop_requested = false;
    running = true;
    thread = std::thread(std::move(run));
  }
};

// Runs a recorder thread's `body`; nothing may leave the thread (an exception
// would end the process), so whatever it throws goes to `fail` with its
// what() (or `unknown`), and `running` is false at the end.
template <typename Body, typename Fail>
void run_guarded(std::atomic<bool>& running, const char* unknown, Body body, Fail fail) noexcept {
  try {
    body();
  } catch (const std::exception& e) {
    fail(e.what());
  } catch (...) {
    fail(unknown);
  }
  running = false;
}

}  // namespace midimotion::capture::internal
