#!/usr/bin/env python3
"""Display protocol 1.2 against the running daemon: VERSION says 1.2;
"state" gives the latest FIT and VECTOR lines exactly as they were sent and
a STATUS, so that a display connecting late shows the correction in force
at once; "surveys" gives the survey log's records after an id, exactly as
logged, in pages of "limit" with "more" and "last_id" to go on from; a bad
request is an ERROR and the connection stays. SURVEYS and STATE carry the
survey log's id, the one in the header of the state directory's
surveys.jsonl; it survives a restart of mwdd, and a version-1 log (no header)
is upgraded at start with a new id, its records byte for byte, and says so."""
import argparse
import json
import os
import re
import time
import zlib

from mwdd_harness import Checks, Client, Daemon, DEFAULT_SCALES, workdir

CONFIG = """
[link]
kind = "sim"
[sim]
scenario = "demo"
rate_hz = 100
rpm = 30
[field]
total_nt = 50000.0
dip_deg = 60.0
[display]
socket = "{socket}"
[state]
directory = "{state}"
""" + DEFAULT_SCALES


UUID4 = re.compile(r"^[0-9a-f]{8}-[0-9a-f]{4}-4[0-9a-f]{3}-[89ab][0-9a-f]{3}-[0-9a-f]{12}$")


def read_log_file(state):
    """The header (parsed, or None) and the records of surveys.jsonl, and its bytes."""
    data = open(os.path.join(state, "surveys.jsonl"), "rb").read()
    lines = data.split(b"\n")[:-1]
    header = None
    if lines and lines[0].startswith(b'{"format":"mwdd-survey-log"'):
        raw = lines.pop(0)
        h = json.loads(raw)
        body = raw[:raw.rindex(b'"crc32":')]
        header = h if h.get("crc32") == "%08x" % zlib.crc32(body) else None
    return header, [json.loads(l) for l in lines], data


def surveys_reply(client, since=0):
    records, end = [], None
    client.send(json.dumps({"cmd": "surveys", "since": since}) + "\n")
    for o in client.lines(5):
        if o.get("class") == "SURVEY_RECORD":
            records.append(o["survey"])
        if o.get("class") == "SURVEYS":
            end = o
            break
    return records, end


def state_reply(client):
    client.send('{"cmd":"state"}\n')
    return client.first("STATE", 5.0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mwdd", required=True)
    args = ap.parse_args()
    t = Checks()
    d = Daemon(args.mwdd, workdir("mwdd-proto12-"), CONFIG).start()
    watcher = Client(d.socket)
    version = watcher.first("VERSION", 5.0)
    t.check("VERSION says protocol 1.2 or a later 1.x", version and version.get("proto_major") == 1 and
            version.get("proto_minor", 0) >= 2,
            json.dumps(version))
    early = Client(d.socket)
    early.send('{"cmd":"watch","rate_hz":1}\n{"cmd":"state"}\n')
    st0 = early.first("STATE", 5.0)
    early.close()
    t.check("state before the first fit: fit and vector null, a STATUS", st0 and st0["fit"] is None and
            st0["vector"] is None and st0["status"]["class"] == "STATUS", json.dumps(st0)[:300])

    # Every FIT and VECTOR line the watcher sees, throughout.
    fits, vectors = [], []

    def until(cls, seconds, pred=lambda o: True):
        for o in watcher.lines(seconds):
            if o.get("class") == "FIT":
                fits.append(o)
            if o.get("class") == "VECTOR":
                vectors.append(o)
            if o.get("class") == cls and pred(o):
                return o
        return None
    until("VECTOR", 30, lambda o: len(fits) >= 2)
    stations = []
    for _ in range(5):
        watcher.send('{"cmd":"survey","force":true}\n')
        stations.append(until("STATION", 10.0))
    seen_fits, seen_vectors = len(fits), len(vectors)
    late = Client(d.socket)
    late.send('{"cmd":"watch","rate_hz":1}\n{"cmd":"state"}\n')
    st = late.first("STATE", 5.0)
    until("SURVEY", 1.0, lambda o: False)  # what was sent meanwhile
    # The latest when asked: the last one seen before, or one that came since.
    t.check("state gives the latest FIT exactly as sent", st and fits and st["fit"] in fits[seen_fits - 1:],
            f"{json.dumps(st['fit'])[:200] if st else None} / {json.dumps(fits[-1])[:200] if fits else None}")
    t.check("state gives the latest VECTOR exactly as sent", st and vectors and st["vector"] in vectors[seen_vectors - 1:])
    t.check("state's STATUS is current", st and st["status"]["fits"] >= len(fits))
    se = st.get("settings") if st else None
    t.check("state's settings: the toolface switch, QC limits and the configured reference field",
            se and se["toolface_switch_inc_deg"] == 5.0 and se["data_valid_ms"] == 1000 and
            se["qc"] == {"g_reference": 1.0, "g_limit": 0.003, "b_limit_nt": 300.0, "dip_limit_deg": 0.25} and
            se["reference"] == {"total_nt": 50000.0, "dip_deg": 60.0}, json.dumps(se))

    header, log, _ = read_log_file(d.state)
    t.check("the survey log begins with its header: format version 2, a UUID v4 log id, a sound CRC",
            header is not None and header["format"] == "mwdd-survey-log" and header["version"] == 2 and
            UUID4.match(header["log_id"]) is not None, json.dumps(header))
    log_id = header["log_id"] if header else None
    records, end = surveys_reply(late)
    t.check("surveys since 0 gives every record exactly as logged", records == log and len(log) == 5,
            f"{len(records)} records, {len(log)} in the log")
    t.check("the SURVEYS line closes it", end and end["count"] == 5 and end["last_id"] == log[-1]["id"] and
            not end["more"] and end["next_id"] == log[-1]["id"] + 1, json.dumps(end))
    t.check("the SURVEYS line carries the log id of the log's header", end and log_id and end["log_id"] == log_id,
            f"{end and end.get('log_id')} / {log_id}")
    t.check("the STATE line carries the same log id, at its top level", st and log_id and st.get("log_id") == log_id,
            f"{st and st.get('log_id')} / {log_id}")
    t.check("the logged surveys are the STATION lines' surveys", [s["survey"] for s in stations] == log)

    # Pages of two from the second record on.
    since, pages, got = log[0]["id"], 0, []
    while True:
        late.send(json.dumps({"cmd": "surveys", "since": since, "limit": 2}) + "\n")
        page = []
        for o in late.lines(5):
            if o.get("class") == "SURVEY_RECORD":
                page.append(o["survey"])
            if o.get("class") == "SURVEYS":
                end = o
                break
        pages += 1
        got += page
        since = end["last_id"]
        if not end["more"]:
            break
    t.check("paging with since and limit gives the rest, in order", got == log[1:] and pages == 2,
            f"{pages} pages, ids {[r['id'] for r in got]}")
    late.send('{"cmd":"surveys","since":999999}\n')
    empty = late.first("SURVEYS", 5.0)
    t.check("since past the last id: an empty answer", empty and empty["count"] == 0 and empty["last_id"] == 999999)
    t.check("an empty answer names the log too", empty and log_id and empty.get("log_id") == log_id)
    late.send('{"cmd":"surveys","limit":0}\n{"cmd":"status"}\n')
    err = late.first("ERROR", 5.0)
    t.check("a bad request is an ERROR naming the member", err and "limit" in err.get("detail", ""), json.dumps(err))
    t.check("and the connection stays", late.first("STATUS", 5.0) is not None)
    late.close()
    watcher.close()
    t.check("mwdd stops cleanly", d.stop() == 0)

    # A restart: the same log, the same id, the same records.
    _, _, before = read_log_file(d.state)
    d2 = Daemon(args.mwdd, d.workdir, CONFIG, name="mwdd-restarted").start()
    c = Client(d2.socket)
    st2 = state_reply(c)
    records2, end2 = surveys_reply(c)
    header2, log2, after = read_log_file(d2.state)
    t.check("after a restart the header is as it was", after.startswith(before.split(b"\n")[0] + b"\n"))
    t.check("after a restart STATE and SURVEYS carry the same log id", st2 and end2 and log_id and
            st2.get("log_id") == log_id and end2.get("log_id") == log_id,
            f"{st2 and st2.get('log_id')} {end2 and end2.get('log_id')} / {log_id}")
    t.check("after a restart the same records, the numbering going on", records2 == log and end2 and
            end2["next_id"] == log[-1]["id"] + 1, f"{len(records2)} records")
    c.close()
    t.check("the restarted mwdd stops cleanly", d2.stop() == 0)

    # A version-1 log (no header, as mwdd before format version 2 wrote it):
    # upgraded at start, once, with a new id, and said so in one line.
    path = os.path.join(d.state, "surveys.jsonl")
    records_only = after[after.index(b"\n") + 1:]
    with open(path, "wb") as f:
        f.write(records_only)
    d3 = Daemon(args.mwdd, d.workdir, CONFIG, name="mwdd-upgrade").start()
    c = Client(d3.socket)
    st3 = state_reply(c)
    records3, end3 = surveys_reply(c)
    header3, _, upgraded = read_log_file(d3.state)
    new_id = header3["log_id"] if header3 else None
    t.check("a version-1 log is upgraded at start: a new header, then its records byte for byte",
            header3 is not None and UUID4.match(new_id) is not None and new_id != log_id and
            upgraded == upgraded[:upgraded.index(b"\n") + 1] + records_only, json.dumps(header3))
    said = [l for l in d3.read_log().splitlines() if "upgraded from format version 1" in l]
    t.check("the upgrade is one line in mwdd's log, with the new log id", len(said) == 1 and new_id and new_id in said[0],
            "\n".join(said) or d3.read_log()[-600:])
    t.check("and STATE and SURVEYS carry the new id, with the same records", st3 and end3 and new_id and
            st3.get("log_id") == new_id and end3.get("log_id") == new_id and records3 == log,
            f"{st3 and st3.get('log_id')} {end3 and end3.get('log_id')} / {new_id}")
    c.close()
    t.check("the upgrading mwdd stops cleanly", d3.stop() == 0)
    d4 = Daemon(args.mwdd, d.workdir, CONFIG, name="mwdd-after-upgrade").start()
    t.check("upgraded once: the next start keeps the file as it is", read_log_file(d4.state)[2] == upgraded)
    t.check("and says nothing of an upgrade",
            not [l for l in d4.read_log().splitlines() if "upgraded from format version 1" in l])
    d4.stop()
    t.finish()


if __name__ == "__main__":
    main()
