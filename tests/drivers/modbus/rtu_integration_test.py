#!/usr/bin/env python3
"""End-to-end tests of the Modbus-RTU link on real ptys.

Each case is one ctest test (rtu.e2e.CASE). mwd-sim serves the tool's
register map on a pty it creates; mwd-rtu-probe runs the driver against it
and prints frames and counters; pymodbus (with pyserial) is the independent
peer, as master and as slave; mbpoll is a second, libmodbus-based, peer.
Every wait has a timeout, so nothing can hang.
"""
import argparse
import csv
import math
import os
import shutil
import signal
import subprocess
import sys
import time

AXES = ["gx", "gy", "gz", "hx", "hy", "hz"]
# poll() must return by its max_wait. On a machine busy with builds (and under
# ASan) one call in a run may be descheduled past it; a systematic overrun (a
# sleep in the wrong place) shows in many calls.
SLOW_CALLS_ALLOWED = 1
# Where no timeout is expected, allow the tool (a process on a machine busy with
# builds) to be descheduled for most of a second before a reply counts as lost.
PATIENT = ["--max-wait-ms", "1000", "--response-timeout-ms", "900"]


class Failure(Exception):
    pass


STARTED = []  # every process a case starts; main() kills what is left, even after a failure


def start(cmd, **kw):
    proc = subprocess.Popen(cmd, **kw)
    STARTED.append(proc)
    return proc


def kill_leftovers():
    for proc in STARTED:
        if proc.poll() is None:
            proc.kill()
            proc.wait(timeout=10)


def check(cond, what):
    if not cond:
        raise Failure(what)


def wait_for(pred, timeout_s, what):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if pred():
            return
        time.sleep(0.02)
    raise Failure(f"timed out waiting for {what}")


class Sim:
    """mwd-sim rtu on a pty at `link`; stop() returns its stats."""

    def __init__(self, env, link, extra, truth=None, seed=7):
        # --duration: should this script be killed (a ctest timeout), the tool still ends.
        cmd = [env.sim, "rtu", "--pty", link, "--seed", str(seed), "--duration", "50"] + extra
        if truth:
            cmd += ["--truth-log", truth]
        self.link = link
        self.proc = start(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            wait_for(lambda: os.path.exists(link) or self.proc.poll() is not None, 10, "mwd-sim's pty")
        except Failure:
            self.proc.kill()
            raise
        if self.proc.poll() is not None:
            out, err = self.proc.communicate()
            raise Failure(f"mwd-sim exited at start ({self.proc.returncode}): {out}{err}")

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        try:
            out, err = self.proc.communicate(timeout=15)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            raise Failure("mwd-sim did not stop on SIGTERM")
        check(self.proc.returncode == 0, f"mwd-sim exit {self.proc.returncode}: {err}")
        self.output = out
        stats = {}
        for line in out.splitlines():
            if " stats " in line:
                for kv in line.split(" stats ", 1)[1].split():
                    k, v = kv.split("=")
                    stats[k] = int(v)
        check(stats, f"no stats from mwd-sim: {out}{err}")
        check(not os.path.lexists(self.link), "mwd-sim left its pty link behind")
        return stats


def parse_probe(out):
    result, states = {}, []
    for line in out.splitlines():
        if line.startswith("state "):
            parts = line.split(" ", 3)
            states.append((float(parts[1]), parts[2]))
        elif "=" in line:
            k, v = line.split("=", 1)
            result[k] = v
    for k in ("slow_poll_calls", "poll_calls", "frames", "polls", "timeouts", "crc_errors", "exceptions", "bad_frames", "reconnects"):
        result[k] = int(result[k])
    result["longest_poll_call_ms"] = float(result["longest_poll_call_ms"])
    result["median_delivery_ms"] = float(result["median_delivery_ms"])
    result["states"] = states
    return result


def probe_args(env, device, seconds, extra, frames=None):
    cmd = [env.probe, "--device", device, "--seconds", str(seconds), "--trace"] + extra
    if frames:
        cmd += ["--frames", frames]
    return cmd


def run_probe(env, device, seconds, extra, frames=None):
    r = subprocess.run(probe_args(env, device, seconds, extra, frames), capture_output=True, text=True,
                       timeout=seconds + 30)
    check(r.returncode == 0, f"probe exit {r.returncode}: {r.stderr}")
    return parse_probe(r.stdout)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def same_sample(frame, row):
    return (all(int(frame[a]) == int(row[a]) for a in AXES) and int(frame["counter"]) == int(row["counter"]) % 256
            and int(frame["status"]) == int(row["status"]))


def match_in_order(frames, truth, replies=("ok",)):
    """Every frame is a truth row, in order; returns the matched row indices."""
    j, idx = 0, []
    for f in frames:
        while j < len(truth) and not same_sample(f, truth[j]):
            j += 1
        check(j < len(truth), f"frame seq {f['seq']} ({[f[a] for a in AXES]}) is not in the truth log, in order")
        check(truth[j]["reply"] in replies, f"frame seq {f['seq']} was served as '{truth[j]['reply']}'")
        idx.append(j)
        j += 1
    return idx


def check_model(frames):
    """The counts are the model's: 1 g is 16384 counts, the field 50000 nT x 0.4."""
    for f in frames:
        g = math.sqrt(sum(int(f[a]) ** 2 for a in AXES[:3]))
        h = math.sqrt(sum(int(f[a]) ** 2 for a in AXES[3:]))
        check(abs(g - 16384) < 200, f"|g| = {g:.0f} counts, not about 16384")
        check(5000 < h < 40000, f"|h| = {h:.0f} counts is implausible")


def check_poll_bound(p):
    check(p["poll_calls"] > 0 and p["slow_poll_calls"] <= SLOW_CALLS_ALLOWED,
          f"{p['slow_poll_calls']} of {p['poll_calls']} poll() calls overran max_wait (longest "
          f"{p['longest_poll_call_ms']} ms)")


def check_attitude(frames, truth, idx):
    """Inclination and gravity toolface from the frames' counts agree with the
    model's truth (README: I = atan2(|Gxy|, Gz), toolface = atan2(Gy, -Gx))."""
    for f, j in zip(frames, idx):
        gx, gy, gz = (int(f[a]) for a in AXES[:3])
        inc = math.degrees(math.atan2(math.hypot(gx, gy), gz))
        tf = math.degrees(math.atan2(gy, -gx)) % 360.0
        row = truth[j]
        check(abs(inc - float(row["inclination_deg"])) < 0.5, f"inclination {inc:.2f} vs truth {row}")
        dtf = (tf - float(row["toolface_deg"]) + 180.0) % 360.0 - 180.0
        check(abs(dtf) < 0.5, f"toolface {tf:.2f} vs truth {row}")


def state_names(p):
    return [s for _, s in p["states"]]


def check_clean(p):
    for k in ("timeouts", "crc_errors", "exceptions", "bad_frames", "reconnects"):
        check(p[k] == 0, f"{k} = {p[k]} on a clean line")
    check(p["state"] == "up", f"state {p['state']}")


# ---------------------------------------------------------------- cases

def sim_truth(env, extra):
    link, truth, frames = env.path("tool"), env.path("truth.csv"), env.path("frames.csv")
    sim = Sim(env, link, ["--baud", "115200"], truth)
    p = run_probe(env, link, 1.5, ["--baud", "115200", "--rate", "100"] + PATIENT + extra, frames)
    stats = sim.stop()
    check_clean(p)
    check(p["frames"] >= 100, f"only {p['frames']} frames in 1.5 s at 100 Hz")
    check_poll_bound(p)
    check(stats["data_replies"] == p["frames"], f"sim served {stats['data_replies']}, probe got {p['frames']}")
    fr, tr = read_csv(frames), read_csv(truth)
    idx = match_in_order(fr, tr)
    check(idx == list(range(idx[0], idx[0] + len(idx))), "frames skip samples on a clean line")
    check([int(f["seq"]) for f in fr] == list(range(1, len(fr) + 1)), "seq does not count 1, 2, 3, ...")
    check_model(fr)
    check_attitude(fr, tr, idx)
    dt = (int(fr[-1]["mono_ns"]) - int(fr[0]["mono_ns"])) / (len(fr) - 1) / 1e6
    check(9.0 < dt < 12.0, f"mean interval {dt:.2f} ms at 100 Hz")
    return p


def case_sim_truth(env):
    # Pipelined (the default at 100 Hz): each reply is read when the next
    # request goes out, so a frame reaches the caller about one period after
    # its sample; the last reply is still taken at the stop (finish_in_flight),
    # so the probe has every sample the tool served.
    p = sim_truth(env, [])
    check(5.0 < p["median_delivery_ms"] < 12.0,
          f"median sample-to-delivery {p['median_delivery_ms']} ms: not one 10 ms period (pipelined)")


def case_sim_truth_unpipelined(env):
    # rtu.pipeline = false: every reply is waited for and handed on at once.
    p = sim_truth(env, ["--no-pipeline"])
    check(p["median_delivery_ms"] < 3.0,
          f"median sample-to-delivery {p['median_delivery_ms']} ms: replies not handed on at once")


def case_sim_holding_registers(env):
    link, truth, frames = env.path("tool"), env.path("truth.csv"), env.path("frames.csv")
    sim = Sim(env, link, ["--address", "100"], truth)
    # FC03 at the map's address, 7 registers (no status): 19200 8E1 allows 48.5 Hz.
    p = run_probe(env, link, 1.0, ["--fc", "3", "--address", "100", "--count", "7", "--rate", "40"] + PATIENT, frames)
    # The wrong address: the tool answers with an exception, counted as such.
    q = run_probe(env, link, 0.5, ["--address", "0", "--rate", "20"])
    stats = sim.stop()
    check_clean(p)
    check(p["frames"] >= 30, f"only {p['frames']} frames")
    match_in_order(read_csv(frames), read_csv(truth))
    check(q["frames"] == 0 and q["exceptions"] >= 5, f"wrong address: {q['frames']} frames, {q['exceptions']} exceptions")
    check("Illegal data address" in q["last_error"], q["last_error"])
    check(q["state"] != "up", "up without a frame")
    check(stats["data_replies"] == p["frames"], "the exceptions consumed samples")


def case_rate_refused(env):
    def refused(args):
        r = subprocess.run([env.probe, "--device", "/dev/null", "--seconds", "0"] + args, capture_output=True,
                           text=True, timeout=10)
        return r.returncode, r.stderr

    rc, err = refused(["--baud", "19200", "--rate", "50"])
    check(rc == 2 and "rtu.poll_rate_hz: 50.0 Hz" in err and "at most 48.5 Hz" in err, f"19200: {rc} {err}")
    rc, err = refused(["--baud", "115200", "--rate", "160"])
    check(rc == 2 and "at most 159.5 Hz" in err, f"115200: {rc} {err}")
    rc, err = refused(["--baud", "115200", "--rate", "159"])
    check(rc == 0, f"159 Hz at 115200 was refused: {err}")
    rc, err = refused(["--slave", "0"])
    check(rc == 2 and "rtu.slave_id" in err, err)


class SocatPair:
    """Two linked ptys from socat, at links a and b."""

    def __init__(self, a, b):
        self.proc = start(["socat", "pty,raw,echo=0,link=" + a, "pty,raw,echo=0,link=" + b],
                                     stderr=subprocess.DEVNULL)
        wait_for(lambda: os.path.exists(a) and os.path.exists(b), 10, "socat's pty pair")

    def close(self):
        self.proc.terminate()
        self.proc.wait(timeout=10)


def case_sim_on_device(env):
    """mwd-sim --device: serving on a serial device it opens (one end of a socat pair)."""
    a, b, frames = env.path("pair-a"), env.path("pair-b"), env.path("frames.csv")
    pair = SocatPair(a, b)
    sim = start([env.sim, "rtu", "--device", a, "--baud", "115200", "--slave", "9", "--duration", "50"],
                           stdout=subprocess.PIPE, text=True)
    try:
        p = run_probe(env, b, 1.0, ["--baud", "115200", "--slave", "9", "--rate", "100"] + PATIENT, frames)
    finally:
        sim.send_signal(signal.SIGTERM)
        out, _ = sim.communicate(timeout=15)
        pair.close()
    check(sim.returncode == 0 and "slave 9 on " + a in out, out)
    check_clean(p)
    check(p["frames"] >= 60, f"only {p['frames']} frames")
    check_model(read_csv(frames))


def case_rs485_on_pty(env):
    """RS-485 mode is set after connect (libmodbus has no descriptor before);
    a pty has no RS-485 mode, so the kernel's refusal must be what is reported."""
    link = env.path("tool")
    sim = Sim(env, link, [])
    p = run_probe(env, link, 0.3, ["--rs485", "--reconnect-min-ms", "50"])
    sim.stop()
    check(p.get("open_failed", "").startswith("rtu.rs485: cannot set RS-485 mode on " + link), str(p))
    check(p["state"] == "down" and p["polls"] == 0, f"state {p['state']}, polls {p['polls']}")


def case_mbpoll(env):
    mbpoll = shutil.which("mbpoll")
    check(mbpoll, "mbpoll is not installed (scripts/debian-packages.txt)")
    link, truth = env.path("tool"), env.path("truth.csv")
    sim = Sim(env, link, ["--baud", "115200"], truth)
    reads = []
    for table in ("3", "4", "3"):  # input registers, holding registers, input again
        r = subprocess.run([mbpoll, "-m", "rtu", "-a", "1", "-b", "115200", "-P", "even", "-t", table, "-0", "-r",
                            "0", "-c", "8", "-1", link], capture_output=True, text=True, timeout=15)
        check(r.returncode == 0, f"mbpoll: {r.stdout}{r.stderr}")
        values = {}
        for line in r.stdout.splitlines():
            if line.startswith("[") and "]:" in line:
                k, v = line.split("]:")
                values[int(k[1:])] = int(v.split()[0])
        check(sorted(values) == list(range(8)), f"mbpoll printed {values}")
        reads.append([values[i] for i in range(8)])
    sim.stop()
    tr = read_csv(truth)
    check(len(tr) == 3, f"{len(tr)} samples served for 3 reads")
    for regs, row in zip(reads, tr):
        signed = [v - 65536 if v >= 32768 else v for v in regs[:6]]
        check(signed == [int(row[a]) for a in AXES], f"mbpoll read {signed}, the model sent {row}")
        check(regs[6] == int(row["counter"]) and regs[7] == int(row["status"]), "counter or status differ")


def case_pymodbus_master(env):
    from pymodbus.client import ModbusSerialClient

    link, truth = env.path("tool"), env.path("truth.csv")
    # A pty keeps no parity bit and pyserial refuses one there: 8N1 on both ends.
    sim = Sim(env, link, ["--baud", "115200", "--parity", "N"], truth)
    client = ModbusSerialClient(port=link, baudrate=115200, parity="N", stopbits=1, bytesize=8, timeout=1)
    check(client.connect(), "pymodbus cannot open the pty")
    got = []
    try:
        for i in range(30):
            rr = client.read_input_registers(0, 8, slave=1) if i % 3 else client.read_holding_registers(0, 8, slave=1)
            check(not rr.isError(), f"pymodbus read {i}: {rr}")
            got.append(list(rr.registers))
        bad = client.read_input_registers(100, 8, slave=1)
        check(bad.isError() and getattr(bad, "exception_code", None) == 2, f"read beyond the map gave {bad}")
    finally:
        client.close()
    sim.stop()
    tr = read_csv(truth)
    check(len(tr) == 30, f"{len(tr)} samples for 30 reads")
    for k, (regs, row) in enumerate(zip(got, tr)):
        signed = [v - 65536 if v >= 32768 else v for v in regs[:6]]
        check(signed == [int(row[a]) for a in AXES], f"read {k}: {signed} vs {row}")
        check(regs[6] == k and regs[7] == int(row["status"]), f"read {k}: counter {regs[6]}")


PYMODBUS_INPUT = [0xFFFF, 0x8000, 16384, 100, 65536 - 200, 20000, 0x0102, 0x0001]
PYMODBUS_HOLDING = [1, 2, 3, 65535, 65534, 65533, 0x00FF, 0x0000]


def serve_pymodbus(port):
    """Runs pymodbus's serial RTU server with fixed registers (a subprocess)."""
    from pymodbus.datastore import ModbusSequentialDataBlock, ModbusServerContext, ModbusSlaveContext
    from pymodbus.server import StartSerialServer
    from pymodbus.transaction import ModbusRtuFramer

    store = ModbusSlaveContext(ir=ModbusSequentialDataBlock(0, PYMODBUS_INPUT),
                               hr=ModbusSequentialDataBlock(0, PYMODBUS_HOLDING), zero_mode=True)
    StartSerialServer(context=ModbusServerContext(slaves={3: store}, single=False), framer=ModbusRtuFramer,
                      port=port, baudrate=115200, parity="N", stopbits=1, bytesize=8, timeout=0.005)


def case_pymodbus_slave(env):
    a, b = env.path("pair-a"), env.path("pair-b")
    pair = SocatPair(a, b)
    server = None
    try:
        server = start([sys.executable, os.path.abspath(__file__), "serve_pymodbus", "--port", a],
                                  stderr=subprocess.PIPE, text=True)
        common = ["--baud", "115200", "--parity", "N", "--slave", "3", "--rate", "50", "--until-frames", "25",
                  "--response-timeout-ms", "200"]
        fi, fh = env.path("input.csv"), env.path("holding.csv")
        p = run_probe(env, b, 10, common, fi)
        q = run_probe(env, b, 10, common + ["--fc", "3"], fh)
    finally:
        if server:
            server.kill()
            server.wait(timeout=10)
        pair.close()
    for res, path, regs in ((p, fi, PYMODBUS_INPUT), (q, fh, PYMODBUS_HOLDING)):
        check(res["frames"] >= 25 and res["state"] == "up", f"{res['frames']} frames, state {res['state']}")
        check(res["crc_errors"] == 0 and res["bad_frames"] == 0 and res["exceptions"] == 0, f"errors: {res}")
        signed = [v - 65536 if v >= 32768 else v for v in regs[:6]]
        for f in read_csv(path):
            check([int(f[x]) for x in AXES] == signed, f"decoded {f}, pymodbus holds {signed}")
            check(int(f["counter"]) == regs[6] & 0xFF and int(f["status"]) == regs[7], f"counter/status {f}")


FAULT_PROBE = ["--rate", "40", "--response-timeout-ms", "50", "--byte-timeout-ms", "10", "--offline-after", "3",
               "--reconnect-min-ms", "50", "--reconnect-max-ms", "200", "--max-wait-ms", "100"]


def check_recovered(p, bad_state):
    names = state_names(p)
    check(bad_state in names, f"never {bad_state}: {p['states']}")
    after = names[names.index(bad_state):]
    check("up" in after, f"not up again after {bad_state}: {p['states']}")
    check(p["state"] == "up", f"ended {p['state']}")
    check(p["reconnects"] == 1, f"reconnects = {p['reconnects']}")
    check_poll_bound(p)


def case_fault_tool_silent(env):
    link, truth, frames = env.path("tool"), env.path("truth.csv"), env.path("frames.csv")
    sim = Sim(env, link, ["--silence", "1.0:1.0"], truth)
    p = run_probe(env, link, 3.5, FAULT_PROBE, frames)
    stats = sim.stop()
    check_recovered(p, "tool-offline")
    # Each unanswered request is one timeout; a loaded machine may add one or two.
    check(p["timeouts"] >= 3 and stats["silenced"] <= p["timeouts"] <= stats["silenced"] + 2,
          f"timeouts {p['timeouts']}, requests left unanswered {stats['silenced']}")
    check(p["crc_errors"] == 0 and p["bad_frames"] == 0, f"errors: {p}")
    tr = read_csv(truth)
    idx = match_in_order(read_csv(frames), tr)
    check(float(tr[idx[-1]]["t_s"]) > 2.2, "no frames after the tool came back")


def case_fault_tool_restart(env):
    link, t1, t2, frames = env.path("tool"), env.path("truth1.csv"), env.path("truth2.csv"), env.path("frames.csv")
    sim = Sim(env, link, [], t1)
    probe = start(probe_args(env, link, 4.0, FAULT_PROBE, frames), stdout=subprocess.PIPE, text=True)
    time.sleep(1.2)
    sim.stop()  # the tool's process ends: its pty is gone
    time.sleep(1.0)
    sim = Sim(env, link, [], t2, seed=8)
    out, _ = probe.communicate(timeout=30)
    sim.stop()
    check(probe.returncode == 0, "probe failed")
    p = parse_probe(out)
    check_recovered(p, "down")
    check("device lost" in p["last_error"] or p["last_error"].startswith("cannot open"), p["last_error"])
    fr = read_csv(frames)
    first, second = read_csv(t1), read_csv(t2)
    idx = match_in_order(fr, first + second)
    check(idx[0] < len(first) and idx[-1] >= len(first), "frames are not from both runs of the tool")


def case_fault_pty_reopen(env):
    link, truth, frames = env.path("tool"), env.path("truth.csv"), env.path("frames.csv")
    sim = Sim(env, link, ["--reopen", "1.0", "--reopen-gap", "0.5"], truth)
    p = run_probe(env, link, 3.5, FAULT_PROBE, frames)
    stats = sim.stop()
    check(sim.output.count(" on /dev/pts/") == 2, f"the pty was not reopened: {sim.output}")
    check_recovered(p, "down")
    tr = read_csv(truth)
    idx = match_in_order(read_csv(frames), tr)
    check(float(tr[idx[-1]]["t_s"]) > 2.0, "no frames after the pty came back")
    check(stats["data_replies"] >= p["frames"], "more frames than samples")


def case_fault_crc(env):
    link, truth, frames = env.path("tool"), env.path("truth.csv"), env.path("frames.csv")
    sim = Sim(env, link, ["--baud", "115200", "--corrupt-crc-every", "10"], truth)
    p = run_probe(env, link, 2.0, ["--baud", "115200", "--rate", "100"] + PATIENT, frames)
    stats = sim.stop()
    check(stats["crc_corrupted"] >= 15, f"only {stats['crc_corrupted']} corrupted replies")
    check(p["crc_errors"] == stats["crc_corrupted"], f"crc_errors {p['crc_errors']} vs {stats['crc_corrupted']} sent")
    check(p["frames"] == stats["data_replies"] - stats["crc_corrupted"], f"frames {p['frames']} vs {stats}")
    check(p["timeouts"] == 0 and p["bad_frames"] == 0 and p["exceptions"] == 0, f"other errors: {p}")
    check(p["state"] == "up" and p["reconnects"] == 0, f"state {p['state']}, reconnects {p['reconnects']}")
    match_in_order(read_csv(frames), read_csv(truth))  # never a corrupted one


def case_fault_noise(env):
    link, truth, frames = env.path("tool"), env.path("truth.csv"), env.path("frames.csv")
    sim = Sim(env, link, ["--baud", "115200", "--noise-every", "5", "--noise-bytes", "4"], truth)
    p = run_probe(env, link, 2.0, ["--baud", "115200", "--rate", "100", "--byte-timeout-ms", "10"] + PATIENT, frames)
    stats = sim.stop()
    errors = p["crc_errors"] + p["bad_frames"] + p["timeouts"]
    check(stats["noise_bursts"] >= 30, f"only {stats['noise_bursts']} noise bursts")
    check(stats["noise_bursts"] <= errors <= 2 * stats["noise_bursts"],
          f"{stats['noise_bursts']} bursts, errors crc {p['crc_errors']} bad {p['bad_frames']} timeouts {p['timeouts']}")
    check(p["frames"] >= stats["data_replies"] - 2 * stats["noise_bursts"], f"frames {p['frames']} of {stats}")
    check(p["state"] == "up", f"state {p['state']}")
    match_in_order(read_csv(frames), read_csv(truth))  # only clean replies are taken


def case_fault_exception(env):
    link, truth, frames = env.path("tool"), env.path("truth.csv"), env.path("frames.csv")
    sim = Sim(env, link, ["--baud", "115200", "--exception-every", "4"], truth)
    p = run_probe(env, link, 2.0, ["--baud", "115200", "--rate", "100"] + PATIENT, frames)
    stats = sim.stop()
    check(stats["exceptions_sent"] >= 30, f"only {stats['exceptions_sent']} exceptions sent")
    check(p["exceptions"] == stats["exceptions_sent"], f"exceptions {p['exceptions']} vs {stats['exceptions_sent']}")
    check(p["frames"] == stats["data_replies"], f"frames {p['frames']} vs {stats['data_replies']}")
    check("busy" in p["last_error"], p["last_error"])
    check(p["timeouts"] == 0 and p["crc_errors"] == 0 and p["bad_frames"] == 0, f"other errors: {p}")
    check(p["state"] == "up", f"state {p['state']}")
    idx = match_in_order(read_csv(frames), read_csv(truth))
    check(idx == list(range(idx[0], idx[0] + len(idx))), "an exception reply cost a sample")


class Env:
    def __init__(self, args, case):
        self.sim, self.probe = args.sim, args.probe
        self.dir = os.path.join(args.workdir, case)
        shutil.rmtree(self.dir, ignore_errors=True)
        os.makedirs(self.dir)

    def path(self, name):
        return os.path.join(self.dir, name)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("--sim")
    ap.add_argument("--probe")
    ap.add_argument("--workdir", default="/tmp/mwd-rtu-e2e")
    ap.add_argument("--port")
    args = ap.parse_args()
    if args.case == "serve_pymodbus":
        serve_pymodbus(args.port)
        return 0
    fn = globals().get("case_" + args.case)
    if fn is None:
        print(f"unknown case {args.case}", file=sys.stderr)
        return 2
    try:
        fn(Env(args, args.case))
    except Failure as e:
        print(f"FAIL {args.case}: {e}", file=sys.stderr)
        return 1
    finally:
        kill_leftovers()
    print(f"PASS {args.case}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
