#!/usr/bin/env python3
"""mwd-uplink over TLS, with certificates made here with openssl: a test CA,
the broker's certificate for localhost, a client certificate, and the bad
ones (signed by another CA, expired, naming another host). Debian's
mosquitto requires the client certificate and a user name and password
(mosquitto_passwd). The good configuration publishes, with the password
read from a 0600 file; each bad one is refused with one clear log line per
attempt and sends no data (the broker never sees an MQTT CONNECT from it);
a wrong password is one line per backoff, never the password itself."""
import argparse
import os
import re
import subprocess
import time

from uplink_harness import (MWDD_CONFIG, Broker, Checks, Client, Daemon, Subscriber, Uplink, take_surveys,
                            uplink_config, wait_for, workdir)


def sh(*args, **kw):
    subprocess.run(list(args), check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, **kw)


class Pki:
    def __init__(self, d):
        self.d = d

    def p(self, name):
        return os.path.join(self.d, name)

    def key(self, name):
        sh("openssl", "genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-out", self.p(name))
        return self.p(name)

    def ca(self, name):
        key = self.key(name + ".key")
        sh("openssl", "req", "-x509", "-new", "-key", key, "-days", "30", "-subj", "/CN=" + name, "-out", self.p(name + ".pem"))
        return self.p(name + ".pem")

    def cert(self, name, ca, san, past=False, client=False):
        key = self.key(name + ".key")
        csr = self.p(name + ".csr")
        sh("openssl", "req", "-new", "-key", key, "-subj", "/CN=" + name, "-out", csr)
        ext = self.p(name + ".ext")
        with open(ext, "w") as f:
            f.write(("extendedKeyUsage=clientAuth\n" if client else "extendedKeyUsage=serverAuth\n") +
                    (f"subjectAltName={san}\n" if san else ""))
        cmd = ["openssl", "x509", "-req", "-in", csr, "-CA", ca, "-CAkey", ca[:-4] + ".key", "-CAcreateserial",
               "-days", "1" if past else "30", "-extfile", ext, "-out", self.p(name + ".pem")]
        # An expired certificate: signed "in 2020" for one day (faketime, as the clock-jump tests use).
        sh(*(["faketime", "2020-01-01 00:00:00"] + cmd if past else cmd))
        return self.p(name + ".pem"), key


def tls_broker(wd, name, pki_ca, cert, key, passwd):
    return Broker(wd, name=name, listener_extra=f"cafile {pki_ca}\ncertfile {cert}\nkeyfile {key}\n"
                                                "require_certificate true\n",
                  conf_extra=f"allow_anonymous false\npassword_file {passwd}\n").start()


def config(sock, port, rig, ca, cert, key, pwfile, user="rig", host="localhost"):
    return uplink_config(sock, port, rig, "w1", host=host, reconnect=(0.5, 2.0), extra=f"""
[tls]
enabled = true
ca_file = "{ca}"
certificate = "{cert}"
key = "{key}"
[auth]
username = "{user}"
password_file = "{pwfile}"
""")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mwdd", required=True)
    ap.add_argument("--mwd-uplink", required=True)
    args = ap.parse_args()
    t = Checks()
    wd = workdir("uplink-tls-")
    pki = Pki(wd)
    ca = pki.ca("test-ca")
    other_ca = pki.ca("other-ca")
    good_cert, good_key = pki.cert("broker", ca, "DNS:localhost,IP:127.0.0.1")
    old_cert, old_key = pki.cert("broker-old", ca, "DNS:localhost,IP:127.0.0.1", past=True)
    wrong_cert, wrong_key = pki.cert("broker-other", ca, "DNS:broker.elsewhere.example")
    client_cert, client_key = pki.cert("rig-client", ca, "", client=True)
    passwd = os.path.join(wd, "mosquitto.passwd")
    sh("mosquitto_passwd", "-c", "-b", passwd, "rig", "Correct-Horse-7")
    sh("mosquitto_passwd", "-b", passwd, "centre", "Centre-Pass-9")
    pwfile = os.path.join(wd, "rig.password")
    with open(pwfile, "w") as f:
        f.write("Correct-Horse-7\n")
    os.chmod(pwfile, 0o600)
    badpw = os.path.join(wd, "bad.password")
    with open(badpw, "w") as f:
        f.write("Wrong-Horse-1\n")
    os.chmod(badpw, 0o600)

    good = tls_broker(wd, "good", ca, good_cert, good_key, passwd)
    old = tls_broker(wd, "expired", ca, old_cert, old_key, passwd)
    other = tls_broker(wd, "wrongname", ca, wrong_cert, wrong_key, passwd)
    tls_args = ("--cafile", ca, "--cert", client_cert, "--key", client_key, "-u", "centre", "-P", "Centre-Pass-9",
                "-h", "localhost")
    sub = Subscriber(wd, good.port, client_id="centre", extra=tls_args,
                     probe_args=["-p", str(good.port), *tls_args]).start()
    d = Daemon(args.mwdd, wd, MWDD_CONFIG).start()
    sock = d.socket

    cases = {
        "good": config(sock, good.port, "rig-good", ca, client_cert, client_key, pwfile),
        "wrong-ca": config(sock, good.port, "rig-wrongca", other_ca, client_cert, client_key, pwfile),
        "expired": config(sock, old.port, "rig-expired", ca, client_cert, client_key, pwfile),
        "wrong-name": config(sock, other.port, "rig-wrongname", ca, client_cert, client_key, pwfile),
        "wrong-password": config(sock, good.port, "rig-badpw", ca, client_cert, client_key, badpw),
    }
    ups = {k: Uplink(args.mwd_uplink, wd, v, name="up-" + k).start() for k, v in cases.items()}
    c = Client(sock)
    c.send('{"cmd":"watch","rate_hz":1}\n')
    ids = take_surveys(c, 500.0, 2)
    t.check("mwdd logged 2 surveys", len(ids) == 2, str(ids))
    ok = wait_for(lambda: {i for _, i, o in sub.surveys() if o["rig"] == "rig-good"} >= set(ids), 15)
    t.check("over TLS with a client certificate and a password from a 0600 file, the surveys arrive", ok,
            ups["good"].read_log()[-1500:])
    window_start = time.time()
    time.sleep(4.0)
    window = time.time() - window_start
    rigs = {o["rig"] for _, _, o in sub.surveys()}
    t.check("no survey arrives from any refused configuration", rigs == {"rig-good"}, str(rigs))

    expect = {
        "wrong-ca": "not signed by [tls] ca_file",
        "expired": "certificate has expired",
        "wrong-name": "does not name 'localhost'",
        "wrong-password": "check [auth] username and the password file",
    }
    for name, text in expect.items():
        log = ups[name].read_log()
        lines = [l for l in log.splitlines() if "cannot connect to the MQTT broker" in l]
        t.check(f"{name}: refused with a clear log line ({text!r})", lines and all(text in l for l in lines),
                log[-1200:])
        # reconnect_min_s 0.5 doubling to 2 s: at most ~8 attempts in the whole run.
        t.check(f"{name}: one line per attempt with the delay growing, not a flood ({len(lines)} lines)",
                1 <= len(lines) <= 10 and "next attempt in 2.0 s" in log, log[-600:])
        t.check(f"{name}: mwd-uplink keeps running", ups[name].alive())
    for name in ("wrong-ca", "expired", "wrong-name"):
        broker = {"wrong-ca": good, "expired": old, "wrong-name": other}[name]
        blog = open(broker.log, errors="replace").read()
        t.check(f"{name}: no data sent (the broker never saw an MQTT CONNECT from it)",
                f"mwd-uplink-rig-{name.replace('-', '')}" not in blog, re.findall(r".*New client.*", blog)[-3:])
    allogs = "".join(u.read_log() for u in ups.values())
    t.check("no password in any log", "Correct-Horse" not in allogs and "Wrong-Horse" not in allogs)
    t.check("mwdd unaffected", d.alive())
    print(f"  (refusal window {window:.1f} s)", flush=True)
    for u in ups.values():
        u.stop()
    d.stop()
    sub.stop()
    for b in (good, old, other):
        b.stop()
    t.finish()


if __name__ == "__main__":
    main()
