"""Writes a survey log (surveys.jsonl, format version 2: docs/survey-log.md)
of N records into a state directory, as mwdd would have logged them over a
long run with the link down: the header with a new log id, then records 1..N,
each with its crc32. The record is a real one of mwdd's (its members in
mwdd's order), with id, time, depth and angles varied. Used by the backlog
test and the drain benchmark (bench/uplink)."""
import os
import sys
import uuid
import zlib

RECORD = ('{{"format":"mwdd-survey","version":1,"id":{id},"utc":"{utc}","utc_ns":{utc_ns},"trigger":"still",'
          '"md_m":{md:.3f},"frames":2001,"g":[-0.994560,0.104375,0.000026],"h":[-15387.71,5264.16,9460.40],'
          '"inclination_deg":{inc:.4f},"azimuth_defined":true,"azimuth_raw_deg":{azr:.4f},"azimuth_vector_deg":null,'
          '"azimuth_compensated_deg":{azi:.4f},"azimuth_true_deg":{azi:.4f},"azimuth_grid_deg":{azi:.4f},'
          '"toolface_deg":25.4098,"toolface_kind":"gravity","total_gravity_g":1.000021,"total_field_nt":49991.20,'
          '"dip_deg":60.0213,"qc":{{"pass":true,"gravity":{{"checked":true,"pass":true,"value":1.000021,'
          '"reference":1.000000,"limit":0.003000}},"field":{{"checked":true,"pass":true,"value":49991.20,'
          '"reference":50000.00,"limit":300.00}},"dip":{{"checked":true,"pass":true,"value":60.0213,'
          '"reference":60.0000,"limit":0.3000}}}},"model":"polynomial","fit_id":{fit},')


def utc_text(ns):
    import time
    s, rest = divmod(ns, 1_000_000_000)
    return time.strftime("%Y-%m-%dT%H:%M:%S", time.gmtime(s)) + ".%03dZ" % (rest // 1_000_000)


def checked(body):
    return body + '"crc32":"%08x"}\n' % zlib.crc32(body.encode())


def fill(state_dir, count, start_ns=1_797_000_000_000_000_000):
    """Returns the log id."""
    os.makedirs(state_dir, exist_ok=True)
    log_id = str(uuid.uuid4())
    path = os.path.join(state_dir, "surveys.jsonl")
    with open(path, "w") as f:
        f.write(checked('{"format":"mwdd-survey-log","version":2,"log_id":"%s","created_utc":"%s",'
                        % (log_id, utc_text(start_ns))))
        chunk = []
        for i in range(1, count + 1):
            ns = start_ns + i * 30_000_000_000
            chunk.append(checked(RECORD.format(id=i, utc=utc_text(ns), utc_ns=ns, md=100.0 + 0.3 * i,
                                               inc=min(90.0, 0.001 * i), azr=(i * 0.01) % 360,
                                               azi=(30.0 + i * 0.001) % 360, fit=1 + i // 50)))
            if len(chunk) >= 5000:
                f.write("".join(chunk))
                chunk = []
        f.write("".join(chunk))
    return log_id


if __name__ == "__main__":
    print(fill(sys.argv[1], int(sys.argv[2])))
