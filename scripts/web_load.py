#!/usr/bin/env python3
"""Load on raymcl-web: N WebSocket viewers at once, each counting what it gets.

Standard library only (a minimal RFC 6455 client). Prints, per viewer kind, the bytes and
messages per second by stream, and the server's /stats (resident memory, bytes sent, messages
dropped by the per-client caps). Used for the numbers in tools/web/README.md:

    scripts/web_load.py --port 8080 --clients 20 --seconds 20
    scripts/web_load.py --port 8080 --clients 10 --slow 10 --seconds 20   # 10 of them ask for less
    scripts/web_load.py --port 8080 --connections 2000                    # idle TCP flood
"""
import argparse
import base64
import json
import os
import socket
import struct
import sys
import threading
import time
import urllib.request

BINARY_KINDS = {1: "map", 2: "free_space", 3: "particles", 4: "depth"}


def handshake(port):
    s = socket.create_connection(("127.0.0.1", port), timeout=10)
    key = base64.b64encode(os.urandom(16)).decode()
    s.sendall((f"GET /ws HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
               f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n").encode())
    reply = b""
    while b"\r\n\r\n" not in reply:
        chunk = s.recv(4096)
        if not chunk:
            raise RuntimeError("closed during the handshake")
        reply += chunk
    head, rest = reply.split(b"\r\n\r\n", 1)
    if b" 101 " not in head.split(b"\r\n")[0]:
        raise RuntimeError(head.split(b"\r\n")[0].decode())
    return s, rest


def send_text(s, text):
    data = text.encode()
    mask = os.urandom(4)
    header = bytes([0x81]) + (bytes([0x80 | len(data)]) if len(data) < 126
                              else bytes([0x80 | 126]) + struct.pack(">H", len(data)))
    s.sendall(header + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(data)))


class Viewer(threading.Thread):
    def __init__(self, port, seconds, slow):
        super().__init__(daemon=True)
        self.port, self.seconds, self.slow = port, seconds, slow
        self.bytes = 0
        self.counts = {}
        self.error = None

    def count(self, kind, size):
        self.counts[kind] = self.counts.get(kind, 0) + 1
        self.bytes += size

    def run(self):
        try:
            s, buf = handshake(self.port)
            if self.slow:
                send_text(s, '{"type":"rates","estimate":2,"particles":0.5,"depth":0.5}')
            end = time.time() + self.seconds
            s.settimeout(0.5)
            message, message_opcode = b"", 0
            while time.time() < end:
                # Parse whole frames out of buf (server frames are not masked); a message may come
                # in fragments (opcode 0 continues it, the FIN bit ends it).
                while len(buf) >= 2:
                    fin, opcode, n = buf[0] & 0x80, buf[0] & 0x0F, buf[1] & 0x7F
                    at = 2
                    if n == 126:
                        if len(buf) < 4:
                            break
                        n, at = struct.unpack(">H", buf[2:4])[0], 4
                    elif n == 127:
                        if len(buf) < 10:
                            break
                        n, at = struct.unpack(">Q", buf[2:10])[0], 10
                    if len(buf) < at + n:
                        break
                    payload, buf = buf[at:at + n], buf[at + n:]
                    if opcode == 9:  # ping: answer, or the server drops us
                        mask = os.urandom(4)
                        s.sendall(bytes([0x8A, 0x80 | len(payload)]) + mask +
                                  bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))
                        continue
                    if opcode in (1, 2):
                        message, message_opcode = payload, opcode
                    elif opcode == 0:
                        message += payload
                    else:
                        continue
                    if not fin:
                        continue
                    if message_opcode == 1:
                        try:
                            kind = json.loads(message).get("type", "?")
                        except ValueError:
                            kind = "bad_json"
                        self.count(kind, len(message))
                    elif message:
                        self.count(BINARY_KINDS.get(message[0], "binary?"), len(message))
                try:
                    chunk = s.recv(1 << 16)
                except socket.timeout:
                    continue
                if not chunk:
                    break
                buf += chunk
            s.close()
        except Exception as e:  # reported, not raised: one viewer's failure is a result
            self.error = str(e)


def stats(port):
    with urllib.request.urlopen(f"http://127.0.0.1:{port}/stats", timeout=10) as r:
        return json.loads(r.read())


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--port", type=int, default=8080)
    p.add_argument("--clients", type=int, default=10, help="WebSocket viewers")
    p.add_argument("--slow", type=int, default=0, help="how many of them ask for the slow-link rates")
    p.add_argument("--seconds", type=float, default=20.0)
    p.add_argument("--connections", type=int, default=0, help="instead: this many idle TCP connections")
    p.add_argument("--pid", type=int, default=0, help="with --connections: the server's pid (its memory is "
                   "read from /proc: a full server refuses /stats too)")
    a = p.parse_args()
    before = stats(a.port)
    if a.connections:
        def rss_kb():
            with open(f"/proc/{a.pid}/status") as f:
                return next(int(line.split()[1]) for line in f if line.startswith("VmRSS:"))
        rss0 = rss_kb() if a.pid else before["rss_kb"]
        held, refused = [], 0
        start = time.time()
        for _ in range(a.connections):
            try:
                held.append(socket.create_connection(("127.0.0.1", a.port), timeout=5))
            except OSError as e:
                print("connect failed:", e)
                break
        rss1 = rss_kb() if a.pid else 0
        time.sleep(1)
        for s in held:  # the server closed those beyond its cap at once: they read EOF
            s.setblocking(False)
            try:
                refused += s.recv(1) == b""
            except (BlockingIOError, ConnectionResetError):
                refused += isinstance(sys.exc_info()[1], ConnectionResetError)
        print(f"{len(held)} connections opened in {time.time() - start:.1f} s, {refused} closed by the "
              f"server at once; rss {rss0} -> {rss1} kB while held")
        # Idle ones are dropped after the request timeout: the server serves again.
        t0 = time.time()
        while True:
            try:
                after = stats(a.port)
                break
            except OSError:
                time.sleep(0.5)
        print(f"/stats answered again after {time.time() - t0:.1f} s (idle connections timed out); "
              f"refused too_many_connections {after['rejected'].get('too_many_connections', 0)}, "
              f"request_timeout {after['rejected'].get('request_timeout', 0)}, rss {after['rss_kb']} kB")
        for s in held:
            s.close()
        return
    viewers = [Viewer(a.port, a.seconds, i < a.slow) for i in range(a.clients)]
    for v in viewers:
        v.start()
    for v in viewers:
        v.join()
    after = stats(a.port)
    for label, group in (("slow-link", [v for v in viewers if v.slow]), ("full", [v for v in viewers if not v.slow])):
        ok = [v for v in group if v.error is None]
        if not group:
            continue
        rate = sum(v.bytes for v in ok) / max(1, len(ok)) / a.seconds
        kinds = sorted({k for v in ok for k in v.counts})
        per = ", ".join(f"{k} {sum(v.counts.get(k, 0) for v in ok) / max(1, len(ok)) / a.seconds:.2f}/s" for k in kinds)
        print(f"{label}: {len(ok)}/{len(group)} viewers, {rate / 1024:.1f} KiB/s each; {per}")
        for v in group:
            if v.error:
                print("  error:", v.error)
    print(f"server: rss {before['rss_kb']} -> {after['rss_kb']} kB, sent "
          f"{(after['bytes_sent'] - before['bytes_sent']) / a.seconds / 1024:.1f} KiB/s in all, "
          f"dropped by caps {after['messages_dropped'] - before['messages_dropped']}, "
          f"bus messages {after['bus']['messages'] - before['bus']['messages']}")


if __name__ == "__main__":
    main()
