#!/usr/bin/env python3
"""Converts real LMS111 CoLa-B (binary) telegrams from SICK's capture into CoLa-A (ASCII) text.

Reads ../shared/data/sick/20210302_lms111.pcapng.json, decodes each binary frame field by field and
writes the same fields as a CoLa-A device writes them (hex numbers without leading zeros, floats
as 8 hex digits, length-prefixed strings). One telegram payload per line (no STX/ETX).
This is a generator for golden files: run it by hand, never from a test.

usage: colab_to_cola_a.py CAPTURE.json OUT_SCANS.txt OUT_REPLIES.txt [N_SCANS]
"""
import json
import struct
import sys


def frames(path):
    for entry in json.load(open(path)):
        tcp = entry["_source"]["layers"]["tcp"]
        raw = bytes(int(b, 16) for b in tcp["tcp.payload"].split(":"))
        while raw:
            assert raw[:4] == b"\x02\x02\x02\x02", raw[:8]
            (n,) = struct.unpack(">I", raw[4:8])
            body, csum = raw[8:8 + n], raw[8 + n]
            x = 0
            for b in body:
                x ^= b
            assert x == csum
            yield body
            raw = raw[9 + n:]


class Reader:
    def __init__(self, b):
        self.b, self.p = b, 0

    def take(self, fmt):
        v = struct.unpack_from(">" + fmt, self.b, self.p)
        self.p += struct.calcsize(">" + fmt)
        return v[0] if len(v) == 1 else v

    def raw(self, n):
        v = self.b[self.p:self.p + n]
        self.p += n
        return v


def hx(v):
    return "%X" % v


def hf(f):
    return "%08X" % struct.unpack(">I", struct.pack(">f", f))[0]


def lstr(s):
    return hx(len(s)) + ((" " + s) if s else "")


def scan_to_ascii(body):
    assert body.startswith(b"sSN LMDscandata ")
    r = Reader(body[len(b"sSN LMDscandata "):])
    out = ["sSN", "LMDscandata"]
    out += [hx(r.take("H")), hx(r.take("H")), hx(r.take("I"))]
    out += [hx(r.take("B")), hx(r.take("B"))]
    out += [hx(r.take("H")), hx(r.take("H")), hx(r.take("I")), hx(r.take("I"))]
    out += [hx(r.take("B")), hx(r.take("B")), hx(r.take("B")), hx(r.take("B"))]
    out += [hx(r.take("H")), hx(r.take("I")), hx(r.take("I"))]
    ne = r.take("H")
    out.append(hx(ne))
    for _ in range(ne):
        out += [hx(r.take("I")), hx(r.take("H"))]
    for width in ("H", "B"):
        nc = r.take("H")
        out.append(hx(nc))
        for _ in range(nc):
            out.append(r.raw(5).decode())
            out += [hf(r.take("f")), hf(r.take("f")), hx(r.take("i") & 0xFFFFFFFF), hx(r.take("H"))]
            cnt = r.take("H")
            out.append(hx(cnt))
            out += [hx(r.take(width)) for _ in range(cnt)]
    pos = r.take("H")
    out.append(hx(pos))
    assert pos == 0
    name = r.take("H")
    out.append(hx(name))
    if name:
        ln = r.take("B") if False else r.take("H")
        out.append(lstr(r.raw(ln).decode()))
    com = r.take("H")
    out.append(hx(com))
    assert com == 0
    tim = r.take("H")
    out.append(hx(tim))
    if tim:
        out += [hx(r.take("H")), hx(r.take("B")), hx(r.take("B")), hx(r.take("B")), hx(r.take("B")),
                hx(r.take("B")), hx(r.take("I"))]
    ev = r.take("H")
    out.append(hx(ev))
    assert ev == 0
    assert r.p == len(r.b), (r.p, len(r.b))
    return " ".join(out)


def main():
    cap, out_scans, out_replies = sys.argv[1:4]
    n_scans = int(sys.argv[4]) if len(sys.argv) > 4 else 5
    scans, replies = [], []
    for body in frames(cap):
        if body.startswith(b"sSN LMDscandata "):
            if len(scans) < n_scans:
                scans.append(scan_to_ascii(body))
        elif body.startswith(b"sAN SetAccessMode "):
            replies.append("sAN SetAccessMode " + hx(body[-1]))
        elif body.startswith(b"sRA LMPoutputRange "):
            r = Reader(body[len(b"sRA LMPoutputRange "):])
            replies.append("sRA LMPoutputRange %s %s %s %s" % (
                hx(r.take("H")), hx(r.take("I")), hx(r.take("i") & 0xFFFFFFFF), hx(r.take("i") & 0xFFFFFFFF)))
        elif body.startswith(b"sRA FirmwareVersion "):
            r = Reader(body[len(b"sRA FirmwareVersion "):])
            replies.append("sRA FirmwareVersion " + lstr(r.raw(r.take("H")).decode()))
    replies = list(dict.fromkeys(replies))
    open(out_scans, "w").write("\n".join(scans) + "\n")
    open(out_replies, "w").write("\n".join(replies) + "\n")
    print(len(scans), "scans,", len(replies), "replies")


if __name__ == "__main__":
    main()
