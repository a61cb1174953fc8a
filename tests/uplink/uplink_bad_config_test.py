#!/usr/bin/env python3
"""`mwd-uplink --check-config` on bad configurations: a missing CA file, an
unreadable or group-readable password file, a bad port, a rig name with '/'
(or '+', '#', a space), a password without TLS to a broker elsewhere, an
unknown key. Each exits 1 and names the key and the reason, and never
prints the password; the good file exits 0. Run as the service's user is
what ExecStartPre does (mwd-uplink.service); here, as root, a mode-0000 file
is still readable, so the unreadable case is a missing file and a
group-readable one."""
import argparse
import os
import subprocess
import tempfile

from uplink_harness import Checks

BASE = """
[site]
rig = "rig-7"
well = "A-12"
[broker]
host = "{host}"
port = {port}
{tls}
{auth}
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mwdd", required=False)
    ap.add_argument("--mwd-uplink", required=True)
    args = ap.parse_args()
    t = Checks()
    wd = tempfile.mkdtemp(prefix="uplink-badconf-")
    ca = os.path.join(wd, "ca.pem")
    open(ca, "w").write("-----BEGIN CERTIFICATE-----\n")
    pw = os.path.join(wd, "password")
    open(pw, "w").write("Very-Secret-77\n")
    os.chmod(pw, 0o600)
    pw_open = os.path.join(wd, "password-open")
    open(pw_open, "w").write("Very-Secret-77\n")
    os.chmod(pw_open, 0o640)

    def run(body):
        path = os.path.join(wd, "c.toml")
        open(path, "w").write(body)
        p = subprocess.run([args.mwd_uplink, "--check-config", "--config", path], capture_output=True, text=True)
        return p.returncode, p.stdout + p.stderr

    def conf(host="127.0.0.1", port="1883", tls="", auth="", rig="rig-7"):
        return BASE.format(host=host, port=port, tls=tls, auth=auth).replace('rig = "rig-7"', f'rig = "{rig}"')

    rc, out = run(conf(tls=f'[tls]\nenabled = true\nca_file = "{ca}"', auth=f'[auth]\nusername = "u"\npassword_file = "{pw}"'))
    t.check("the good configuration: exit 0", rc == 0, out)
    cases = [
        ("a missing CA file", conf(tls='[tls]\nenabled = true\nca_file = "/nonexistent/ca.pem"'),
         ["tls.ca_file", "No such file"]),
        ("TLS on without a CA file", conf(tls="[tls]\nenabled = true"), ["tls.ca_file", "is required"]),
        ("a missing password file", conf(auth=f'[auth]\nusername = "u"\npassword_file = "{wd}/none"'),
         ["password file", "No such file"]),
        ("a password file others can read", conf(auth=f'[auth]\nusername = "u"\npassword_file = "{pw_open}"'),
         ["password file", "readable by others", "LoadCredential"]),
        ("a username with no password and no credential", conf(auth='[auth]\nusername = "u"'),
         ["password", "LoadCredential=mwd-uplink-password"]),
        ("port 0", conf(port="0"), ["broker.port", "1"]),
        ("port 70000", conf(port="70000"), ["broker.port", "65535"]),
        ("a port that is not a number", conf(port='"mqtt"'), ["broker.port"]),
        ("a rig name with '/'", conf(rig="rig/7"), ["site.rig", "'/'"]),
        ("a rig name with '+'", conf(rig="rig+"), ["site.rig", "'+'"]),
        ("a rig name with '#'", conf(rig="rig#"), ["site.rig", "'#'"]),
        ("a rig name with a space", conf(rig="rig 7"), ["site.rig", "spaces"]),
        ("a password without TLS to a broker elsewhere",
         conf(host="10.20.30.40", auth=f'[auth]\nusername = "u"\npassword_file = "{pw}"'),
         ["auth.username", "clear text", "enable [tls]"]),
        ("an unknown key", conf() + "[broker]\n" if False else conf().replace("[broker]", "[broker]\nhostname = \"x\""),
         ["hostname"]),
        ("no [site] well", conf().replace('well = "A-12"', ""), ["site.well", "is required"]),
    ]
    for name, body, needles in cases:
        rc, out = run(body)
        t.check(f"{name}: exit 1, naming {needles}", rc == 1 and all(n in out for n in needles), f"rc {rc}: {out}")
        t.check(f"{name}: the password is never printed", "Very-Secret" not in out)
    rc, out = run(conf(host="localhost", auth=f'[auth]\nusername = "u"\npassword_file = "{pw}"'))
    t.check("a password without TLS to a broker on this machine is allowed", rc == 0, out)
    t.finish()


if __name__ == "__main__":
    main()
