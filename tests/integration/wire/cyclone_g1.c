// cyclone_g1: plays a Unitree G1 on Cyclone DDS (the middleware of unitree_sdk2), so that dart's
// Fast DDS deploy can be checked against it on the wire. Publishes LowState_ on rt/lowstate at
// 500 Hz (tick in ms, mode_machine fixed, IMU upright, motor m at q = 0.001 (m + 1) rad, within
// every G1 joint's soft limits, the CRC) and checks every LowCmd_ read from rt/lowcmd: its CRC,
// mode_pr 0, mode_machine echoed, motors 0-28 mode 1 with finite values, motors 29-34 mode 0 with
// kp = kd = 0. A command with kp 0 on every motor (zero torque, damping) must hold the measured
// pose, so its q* must be the published q exactly (dart's deploy does so: a field-by-field check
// of both directions). At exit it prints one JSON line and returns 0 only when LowCmds came and
// none failed a check.
//
//   cyclone_g1 [--domain D] [--seconds S] [--mode-machine M] [--joint J] [--idle-exit S]
//
// The type support is idlc's from unitree_hg_cyclone.idl (written apart from idl/unitree_hg).
// QoS as unitree_sdk2 and dart's realtime class: best-effort, volatile. Without CYCLONEDDS_URI
// it configures Cyclone for loopback: 127.0.0.1 only, no multicast, unicast discovery to the
// well-known ports of participant indices 0..31 (where dart's loopback profile listens and
// sends).
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds/dds.h"
#include "unitree_hg_cyclone.h"

typedef unitree_hg_msg_dds__LowCmd_ LowCmd;
typedef unitree_hg_msg_dds__LowState_ LowState;

// The sizes unitree_sdk2's CRC is defined over (facts.md): 251 and 523 words with the crc.
_Static_assert(sizeof(LowCmd) == 1004, "LowCmd_ must be 1004 bytes");
_Static_assert(sizeof(LowState) == 2092, "LowState_ must be 2092 bytes");
_Static_assert(sizeof(unitree_hg_msg_dds__MotorCmd_) == 28, "MotorCmd_ must be 28 bytes");
_Static_assert(sizeof(unitree_hg_msg_dds__MotorState_) == 56, "MotorState_ must be 56 bytes");
_Static_assert(offsetof(LowCmd, crc) == 1000, "LowCmd_.crc must be the last word");
_Static_assert(offsetof(LowState, crc) == 2088, "LowState_.crc must be the last word");

enum { kMotors = 35, kActiveMotors = 29, kRateHz = 500 };

// The pose this robot reports: distinct per motor, so that a field read at a wrong offset shows.
static float PublishedQ(int motor) {
  return motor < kActiveMotors ? 0.001f * (float)(motor + 1) : 0;
}

static const char kLoopbackConfig[] =
    "<CycloneDDS><Domain Id=\"any\"><General><Interfaces>"
    "<NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General>"
    "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>"
    "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>";

// CRC-32 as unitree_sdk2's crc32_core: polynomial 0x04C11DB7, initial 0xFFFFFFFF, each word
// MSB first, no reflection, no final xor.
static uint32_t Crc32Words(const uint32_t* words, size_t n) {
  const uint32_t poly = 0x04C11DB7u;
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    const uint32_t data = words[i];
    for (uint32_t bit = 0x80000000u; bit != 0; bit >>= 1) {
      const bool top = (crc & 0x80000000u) != 0;
      crc <<= 1;
      if (top) crc ^= poly;
      if (data & bit) crc ^= poly;
    }
  }
  return crc;
}

// Over the struct's bytes up to its last word (the crc). The copy: reading the struct through a
// uint32_t* would break strict aliasing.
static uint32_t LowCmdCrc(const LowCmd* cmd) {
  uint32_t words[sizeof(LowCmd) / 4];
  memcpy(words, cmd, sizeof(words));
  return Crc32Words(words, sizeof(LowCmd) / 4 - 1);
}

static uint32_t LowStateCrc(const LowState* state) {
  uint32_t words[sizeof(LowState) / 4];
  memcpy(words, state, sizeof(words));
  return Crc32Words(words, sizeof(LowState) / 4 - 1);
}

static double Now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static volatile sig_atomic_t g_stop = 0;
static void OnSignal(int sig) {
  (void)sig;
  g_stop = 1;
}

typedef struct {
  int domain;
  double seconds;
  int mode_machine;
  int joint;
  double idle_exit;  // > 0: stop once LowCmds came and none for this long
} Options;

static void Usage(FILE* out) {
  fprintf(out,
          "usage: cyclone_g1 [--domain D (1)] [--seconds S (10)] [--mode-machine M (5)]\n"
          "                  [--joint J (3): reports its first/last q*]\n"
          "                  [--idle-exit S (0 = off): stop S after the last LowCmd]\n");
}

static bool ParseNumber(const char* text, double lo, double hi, double* value) {
  char* end = NULL;
  errno = 0;
  const double v = strtod(text, &end);
  if (errno != 0 || end == text || *end != '\0' || !(v >= lo && v <= hi)) return false;
  *value = v;
  return true;
}

static bool ParseOptions(int argc, char** argv, Options* o) {
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      Usage(stdout);
      exit(0);
    }
    if (i + 1 >= argc) {
      fprintf(stderr, "cyclone_g1: %s: expected a value\n", a);
      return false;
    }
    const char* v = argv[++i];
    double x = 0;
    bool ok = false;
    if (strcmp(a, "--domain") == 0) {
      ok = ParseNumber(v, 0, 232, &x) && x == floor(x);
      o->domain = (int)x;
    } else if (strcmp(a, "--seconds") == 0) {
      ok = ParseNumber(v, 0.01, 86400, &x);
      o->seconds = x;
    } else if (strcmp(a, "--mode-machine") == 0) {
      ok = ParseNumber(v, 0, 255, &x) && x == floor(x);
      o->mode_machine = (int)x;
    } else if (strcmp(a, "--joint") == 0) {
      ok = ParseNumber(v, 0, kMotors - 1, &x) && x == floor(x);
      o->joint = (int)x;
    } else if (strcmp(a, "--idle-exit") == 0) {
      ok = ParseNumber(v, 0, 3600, &x);
      o->idle_exit = x;
    } else {
      fprintf(stderr, "cyclone_g1: unknown option %s\n", a);
      Usage(stderr);
      return false;
    }
    if (!ok) {
      fprintf(stderr, "cyclone_g1: %s %s: not a valid value\n", a, v);
      return false;
    }
  }
  return true;
}

// ---- the LowState publisher (its own thread, 500 Hz on an absolute schedule) ----

typedef struct {
  dds_entity_t writer;
  int mode_machine;
  atomic_bool stop;
  atomic_long published;
  atomic_long write_errors;
} Publisher;

static void* PublishLoop(void* arg) {
  Publisher* p = (Publisher*)arg;
  LowState state;
  memset(&state, 0, sizeof(state));  // padding too: the CRC covers it
  state.mode_pr = 0;
  state.mode_machine = (uint8_t)p->mode_machine;
  state.imu_state.quaternion[0] = 1.0f;  // upright: w 1, x y z 0
  state.imu_state.accelerometer[2] = 9.81f;
  for (int m = 0; m < kMotors; ++m) {
    state.motor_state[m].mode = m < kActiveMotors ? 1 : 0;
    state.motor_state[m].q = PublishedQ(m);
  }
  const long period_ns = 1000000000L / kRateHz;
  struct timespec next;
  clock_gettime(CLOCK_MONOTONIC, &next);
  uint32_t tick = 0;
  while (!atomic_load(&p->stop)) {
    next.tv_nsec += period_ns;
    while (next.tv_nsec >= 1000000000L) {
      next.tv_nsec -= 1000000000L;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL);
    tick += 1000 / kRateHz;  // ms, as the robot
    state.tick = tick;
    state.crc = LowStateCrc(&state);
    if (dds_write(p->writer, &state) == DDS_RETCODE_OK) {
      atomic_fetch_add(&p->published, 1);
    } else {
      atomic_fetch_add(&p->write_errors, 1);
    }
  }
  return NULL;
}

// ---- the LowCmd checks ----

typedef struct {
  long received, crc_ok, crc_bad, layout_bad;
  long echo_checked, echo_bad;  // commands with kp 0 everywhere: q* must be the published q
  double first_time, last_time, max_gap;
  float first_q, last_q, min_q, max_q;
  char first_problem[160];
} Checks;

static bool Finite(float x) { return isfinite(x) != 0; }

// Returns false (and a reason) when the command breaks unitree_sdk2's LowCmd rules.
static bool LayoutOk(const LowCmd* c, int mode_machine, char* why, size_t n) {
  if (c->mode_pr != 0) {
    snprintf(why, n, "mode_pr %u (expected 0)", (unsigned)c->mode_pr);
    return false;
  }
  if (c->mode_machine != mode_machine) {
    snprintf(why, n, "mode_machine %u (expected %d, echoed from LowState)",
             (unsigned)c->mode_machine, mode_machine);
    return false;
  }
  for (int m = 0; m < kMotors; ++m) {
    const unitree_hg_msg_dds__MotorCmd_* mc = &c->motor_cmd[m];
    if (m < kActiveMotors) {
      if (mc->mode != 1) {
        snprintf(why, n, "motor %d: mode %u (expected 1)", m, (unsigned)mc->mode);
        return false;
      }
      if (!Finite(mc->q) || !Finite(mc->dq) || !Finite(mc->tau) || !Finite(mc->kp) ||
          !Finite(mc->kd) || mc->kp < 0 || mc->kd < 0) {
        snprintf(why, n, "motor %d: q %g dq %g tau %g kp %g kd %g", m, mc->q, mc->dq, mc->tau,
                 mc->kp, mc->kd);
        return false;
      }
    } else if (mc->mode != 0 || mc->kp != 0 || mc->kd != 0) {
      snprintf(why, n, "motor %d: mode %u kp %g kd %g (expected 0, 0, 0)", m, (unsigned)mc->mode,
               mc->kp, mc->kd);
      return false;
    }
  }
  return true;
}

static void Check(Checks* k, const LowCmd* c, const Options* o, double now) {
  char why[160] = "";
  if (k->received == 0) {
    k->first_time = now;
    k->first_q = k->min_q = k->max_q = c->motor_cmd[o->joint].q;
  } else if (now - k->last_time > k->max_gap) {
    k->max_gap = now - k->last_time;
  }
  ++k->received;
  k->last_time = now;
  const float q = c->motor_cmd[o->joint].q;
  k->last_q = q;
  if (q < k->min_q) k->min_q = q;
  if (q > k->max_q) k->max_q = q;
  const uint32_t crc = LowCmdCrc(c);
  if (crc == c->crc) {
    ++k->crc_ok;
  } else {
    ++k->crc_bad;
    snprintf(why, sizeof(why), "crc 0x%08x, computed 0x%08x", (unsigned)c->crc, (unsigned)crc);
  }
  if (!LayoutOk(c, o->mode_machine, why, sizeof(why))) ++k->layout_bad;
  bool limp = true;
  for (int m = 0; m < kActiveMotors; ++m) limp = limp && c->motor_cmd[m].kp == 0;
  if (limp) {
    ++k->echo_checked;
    for (int m = 0; m < kActiveMotors; ++m) {
      if (c->motor_cmd[m].q != PublishedQ(m)) {
        ++k->echo_bad;
        snprintf(why, sizeof(why), "kp 0 but motor %d q* %.9g, measured %.9g", m, c->motor_cmd[m].q,
                 PublishedQ(m));
        break;
      }
    }
  }
  if (why[0] != '\0' && k->first_problem[0] == '\0') {
    snprintf(k->first_problem, sizeof(k->first_problem), "LowCmd %ld: %s", k->received, why);
  }
}

static void PrintJsonString(const char* s) {
  putchar('"');
  for (; *s; ++s) {
    if (*s == '"' || *s == '\\') putchar('\\');
    putchar((unsigned char)*s >= 0x20 ? *s : ' ');
  }
  putchar('"');
}

#define CHECK_DDS(expr, what)                                              \
  do {                                                                     \
    if ((expr) < 0) {                                                      \
      fprintf(stderr, "cyclone_g1: %s: %s\n", what, dds_strretcode(expr)); \
      return 2;                                                            \
    }                                                                      \
  } while (0)

int main(int argc, char** argv) {
  Options o = {.domain = 1, .seconds = 10, .mode_machine = 5, .joint = 3, .idle_exit = 0};
  if (!ParseOptions(argc, argv, &o)) return 2;
  if (getenv("CYCLONEDDS_URI") == NULL) setenv("CYCLONEDDS_URI", kLoopbackConfig, 1);
  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);

  const dds_entity_t participant = dds_create_participant((dds_domainid_t)o.domain, NULL, NULL);
  CHECK_DDS(participant, "dds_create_participant");
  const dds_entity_t state_topic =
      dds_create_topic(participant, &unitree_hg_msg_dds__LowState__desc, "rt/lowstate", NULL, NULL);
  CHECK_DDS(state_topic, "dds_create_topic rt/lowstate");
  const dds_entity_t cmd_topic =
      dds_create_topic(participant, &unitree_hg_msg_dds__LowCmd__desc, "rt/lowcmd", NULL, NULL);
  CHECK_DDS(cmd_topic, "dds_create_topic rt/lowcmd");

  // Best-effort on both sides (a best-effort writer never matches a reliable reader). The reader
  // keeps a deep history so that a late wake-up of this process does not lose commands it is
  // meant to count; depth is local to the reader and does not take part in matching.
  dds_qos_t* wqos = dds_create_qos();
  dds_qset_reliability(wqos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(wqos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(wqos, DDS_HISTORY_KEEP_LAST, 1);
  dds_qos_t* rqos = dds_create_qos();
  dds_qset_reliability(rqos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(rqos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(rqos, DDS_HISTORY_KEEP_LAST, 512);
  const dds_entity_t writer = dds_create_writer(participant, state_topic, wqos, NULL);
  CHECK_DDS(writer, "dds_create_writer rt/lowstate");
  const dds_entity_t reader = dds_create_reader(participant, cmd_topic, rqos, NULL);
  CHECK_DDS(reader, "dds_create_reader rt/lowcmd");
  dds_delete_qos(wqos);
  dds_delete_qos(rqos);

  const dds_entity_t waitset = dds_create_waitset(participant);
  CHECK_DDS(waitset, "dds_create_waitset");
  const dds_entity_t readcond = dds_create_readcondition(reader, DDS_ANY_STATE);
  CHECK_DDS(readcond, "dds_create_readcondition");
  CHECK_DDS(dds_waitset_attach(waitset, readcond, 0), "dds_waitset_attach");

  Publisher pub = {.writer = writer, .mode_machine = o.mode_machine};
  atomic_init(&pub.stop, false);
  atomic_init(&pub.published, 0);
  atomic_init(&pub.write_errors, 0);
  pthread_t thread;
  if (pthread_create(&thread, NULL, PublishLoop, &pub) != 0) {
    fprintf(stderr, "cyclone_g1: pthread_create failed\n");
    return 2;
  }
  fprintf(stderr, "cyclone_g1: domain %d, rt/lowstate at %d Hz (mode_machine %d), for %.1f s\n",
          o.domain, kRateHz, o.mode_machine, o.seconds);

  Checks k;
  memset(&k, 0, sizeof(k));
  const double start = Now();
  LowCmd sample;
  void* samples[1] = {&sample};
  dds_sample_info_t info;
  while (!g_stop) {
    const double now = Now();
    if (now - start >= o.seconds) break;
    if (o.idle_exit > 0 && k.received > 0 && now - k.last_time >= o.idle_exit) break;
    dds_waitset_wait(waitset, NULL, 0, DDS_MSECS(10));
    for (;;) {
      memset(&sample, 0, sizeof(sample));  // the padding the CRC covers stays zero
      const dds_return_t n = dds_take(reader, samples, &info, 1, 1);
      if (n <= 0) break;
      if (info.valid_data) Check(&k, &sample, &o, Now());
    }
  }
  atomic_store(&pub.stop, true);
  pthread_join(thread, NULL);
  dds_delete(participant);

  const double span = k.last_time - k.first_time;
  printf(
      "{\"received\":%ld,\"crc_ok\":%ld,\"crc_bad\":%ld,\"layout_bad\":%ld,\"echo_checked\":%ld,"
      "\"echo_bad\":%ld,"
      "\"joint\":%d,"
      "\"first_q\":%.9g,\"last_q\":%.9g,\"min_q\":%.9g,\"max_q\":%.9g,\"rate_hz\":%.1f,"
      "\"span_s\":%.3f,\"max_gap_ms\":%.1f,\"states_published\":%ld,\"state_write_errors\":%ld,"
      "\"mode_machine\":%d,\"first_problem\":",
      k.received, k.crc_ok, k.crc_bad, k.layout_bad, k.echo_checked, k.echo_bad, o.joint, k.first_q,
      k.last_q, k.min_q, k.max_q, span > 0 ? (double)(k.received - 1) / span : 0.0, span,
      k.max_gap * 1e3, atomic_load(&pub.published), atomic_load(&pub.write_errors), o.mode_machine);
  PrintJsonString(k.first_problem);
  printf("}\n");
  fflush(stdout);
  if (k.received == 0) {
    fprintf(stderr, "cyclone_g1: no LowCmd received on rt/lowcmd\n");
    return 1;
  }
  return k.crc_bad == 0 && k.layout_bad == 0 && k.echo_bad == 0 ? 0 : 1;
}
