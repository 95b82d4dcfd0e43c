// MIDI parse throughput of the midimotion reader and of the peers found at
// build time, on files given on the command line (read into memory first,
// so only parsing is timed).
//
//   bench_midi [--generate OUT.mid] [--min-seconds S] FILE...
//
// --generate writes the large test file first (16 tracks, 200000 notes,
// seeded, with running status, overlaps, controllers and tempo changes) and
// benchmarks it too. One line per (file, reader):
//   file<TAB>reader<TAB>bytes<TAB>notes<TAB>seconds_per_parse
// What each reader does per parse:
//   midimotion: parse, pair notes, convert every event to seconds.
//   libsmf:     smf_load_from_memory (parses every event and computes its
//               seconds), then counts note-ons (it does not pair notes).
//   portSMF:    Alg_seq from a stream (parses and pairs notes into Alg_note
//               durations, in beats), then convert_to_seconds().
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "midimotion/io/smf.h"

#ifdef MIDIMOTION_BENCH_LIBSMF
#include <smf.h>
#endif
#ifdef MIDIMOTION_BENCH_PORTSMF
#include <allegro.h>
#endif

namespace {

using Clock = std::chrono::steady_clock;
using midimotion::io::Song;

std::vector<std::uint8_t> read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(f), {});
}

// A tiny deterministic generator (splitmix64), so the file is the same everywhere.
struct Rand {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }
};

// The large file: written raw (running status, note-on velocity 0 offs) as
// a real sequencer would, 16 tracks x 12500 notes.
std::vector<std::uint8_t> generate_large() {
  Rand rng{20240601};
  std::vector<std::uint8_t> out = {'M', 'T', 'h', 'd', 0, 0, 0, 6, 0, 1, 0, 17, 0x01, 0xE0};  // 480 tpq
  auto be32 = [&out](std::uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<std::uint8_t>(v >> s));
  };
  auto vlq = [](std::vector<std::uint8_t>& b, std::uint32_t v) {
    std::uint8_t tmp[5];
    int n = 0;
    tmp[n++] = v & 0x7F;
    while (v >>= 7) tmp[n++] = 0x80 | (v & 0x7F);
    while (n) b.push_back(tmp[--n]);
  };
  // Conductor: a tempo change every 2 beats (expressive timing).
  {
    std::vector<std::uint8_t> t;
    for (int i = 0; i < 3000; ++i) {
      vlq(t, i == 0 ? 0 : 960);
      const std::uint32_t us = 400000 + static_cast<std::uint32_t>(rng.below(200000));
      t.insert(t.end(), {0xFF, 0x51, 0x03, static_cast<std::uint8_t>(us >> 16), static_cast<std::uint8_t>(us >> 8),
                         static_cast<std::uint8_t>(us)});
    }
    t.insert(t.end(), {0x00, 0xFF, 0x2F, 0x00});
    out.insert(out.end(), {'M', 'T', 'r', 'k'});
    be32(static_cast<std::uint32_t>(t.size()));
    out.insert(out.end(), t.begin(), t.end());
  }
  for (int track = 0; track < 16; ++track) {
    struct Ev {
      std::uint32_t tick;
      std::uint8_t status, a, b;
    };
    std::vector<Ev> ev;
    const int ch = track;
    std::uint32_t tick = 0;
    for (int i = 0; i < 12500; ++i) {
      tick += static_cast<std::uint32_t>(rng.below(240));
      const int pitch = 36 + rng.below(60);
      const auto len = static_cast<std::uint32_t>(30 + rng.below(900));
      ev.push_back({tick, static_cast<std::uint8_t>(0x90 | ch), static_cast<std::uint8_t>(pitch),
                    static_cast<std::uint8_t>(1 + rng.below(127))});
      ev.push_back({tick + len, static_cast<std::uint8_t>(0x90 | ch), static_cast<std::uint8_t>(pitch), 0});
      if (i % 8 == 0)
        ev.push_back({tick, static_cast<std::uint8_t>(0xB0 | ch), 64, static_cast<std::uint8_t>(rng.below(2) * 127)});
    }
    std::stable_sort(ev.begin(), ev.end(), [](const Ev& x, const Ev& y) { return x.tick < y.tick; });
    std::vector<std::uint8_t> t = {0x00, 0xFF, 0x03, 0x05, 'T', 'r', 'a', 'c', 'k', 0x00,
                                   static_cast<std::uint8_t>(0xC0 | ch), static_cast<std::uint8_t>(track * 7)};
    std::uint32_t now = 0;
    unsigned status = 0;
    for (const Ev& e : ev) {
      vlq(t, e.tick - now);
      now = e.tick;
      if (e.status != status) t.push_back(e.status);
      status = e.status;
      t.push_back(e.a);
      t.push_back(e.b);
    }
    t.insert(t.end(), {0x00, 0xFF, 0x2F, 0x00});
    out.insert(out.end(), {'M', 'T', 'r', 'k'});
    be32(static_cast<std::uint32_t>(t.size()));
    out.insert(out.end(), t.begin(), t.end());
  }
  return out;
}

template <class F>
double seconds_per_run(F&& run, double min_seconds) {
  run();  // warm up
  long n = 0;
  const auto start = Clock::now();
  double elapsed = 0.0;
  do {
    run();
    ++n;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  } while (elapsed < min_seconds || n < 3);
  return elapsed / static_cast<double>(n);
}

volatile std::size_t g_sink = 0;

void bench_file(const std::string& name, const std::vector<std::uint8_t>& data, double min_seconds) {
  std::size_t notes = 0;
  try {
    const Song probe = midimotion::io::parse_smf(data.data(), data.size(), name);
    notes = probe.note_count();
  } catch (const std::exception& e) {
    std::printf("# %s: skipped (%s)\n", name.c_str(), e.what());
    return;
  }
  auto report = [&](const char* reader, std::size_t n, double s) {
    std::printf("%s\t%s\t%zu\t%zu\t%.9g\n", name.c_str(), reader, data.size(), n, s);
    std::fflush(stdout);
  };
  report("midimotion", notes, seconds_per_run([&] {
           const Song s = midimotion::io::parse_smf(data.data(), data.size(), name);
           g_sink += s.tracks.size();
         }, min_seconds));
  // Peers run in a child process each: some abort on damaged files.
  auto isolated = [&](const char* reader, auto&& measure) {
    std::fflush(stdout);
    const pid_t pid = fork();
    if (pid == 0) {
      measure();
      std::fflush(stdout);
      _exit(0);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      std::printf("# %s: %s crashed on it (status %d)\n", name.c_str(), reader, status);
  };
  (void)isolated;
#ifdef MIDIMOTION_BENCH_LIBSMF
  isolated("libsmf", [&] {
    std::size_t n = 0;
    bool ok = true;
    const double s = seconds_per_run([&] {
      smf_t* smf = smf_load_from_memory(data.data(), data.size());
      if (!smf) {
        ok = false;
        return;
      }
      std::size_t count = 0;
      for (int t = 1; t <= smf->number_of_tracks; ++t) {
        smf_track_t* track = smf_get_track_by_number(smf, t);
        for (int e = 1; e <= track->number_of_events; ++e) {
          smf_event_t* ev = smf_track_get_event_by_number(track, e);
          if (ev->midi_buffer_length >= 3 && (ev->midi_buffer[0] & 0xF0) == 0x90 && ev->midi_buffer[2] > 0) ++count;
        }
      }
      n = count;
      smf_delete(smf);
    }, min_seconds);
    if (ok) report("libsmf", n, s); else std::printf("# %s: libsmf refused it\n", name.c_str());
  });
#endif
#ifdef MIDIMOTION_BENCH_PORTSMF
  isolated("portSMF", [&] {
    std::size_t n = 0;
    const std::string bytes(data.begin(), data.end());
    const double s = seconds_per_run([&] {
      std::istringstream in(bytes);
      Alg_seq seq(in, true);
      seq.convert_to_seconds();
      std::size_t count = 0;
      for (int t = 0; t < seq.tracks(); ++t) {
        Alg_track_ptr track = seq.track(t);
        for (int e = 0; e < track->length(); ++e)
          if ((*track)[e]->is_note()) ++count;
      }
      n = count;
    }, min_seconds);
    report("portSMF", n, s);
  });
#endif
}

}  // namespace

int main(int argc, char** argv) {
  double min_seconds = 0.5;
  std::vector<std::string> files;
  std::string generate;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--generate" && i + 1 < argc) generate = argv[++i];
    else if (a == "--min-seconds" && i + 1 < argc) min_seconds = std::stod(argv[++i]);
    else files.push_back(a);
  }
  std::printf("# peers:%s%s\n",
#ifdef MIDIMOTION_BENCH_LIBSMF
              " libsmf",
#else
              "",
#endif
#ifdef MIDIMOTION_BENCH_PORTSMF
              " portSMF"
#else
              ""
#endif
  );
  if (!generate.empty()) {
    const auto data = generate_large();
    std::ofstream(generate, std::ios::binary).write(reinterpret_cast<const char*>(data.data()),
                                                    static_cast<std::streamsize>(data.size()));
    files.insert(files.begin(), generate);
  }
  for (const auto& f : files) {
    const auto data = read_file(f);
    std::string name = f.substr(f.find_last_of('/') + 1);
    bench_file(name, data, min_seconds);
  }
  return 0;
}
