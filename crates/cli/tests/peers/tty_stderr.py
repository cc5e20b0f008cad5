"""Runs a command with its stderr on a pseudo-terminal, as a person at a terminal would see it.

Usage: python3 tty_stderr.py TRANSCRIPT COMMAND [ARGS...]

The command's stdin and stdout are this script's; its stderr is the slave side of a new pty
(120 columns wide), and everything drawn there is copied, byte for byte, to the file TRANSCRIPT.
Exits with the command's exit code. For ciberpath's tests of what is shown only on a terminal.
"""
import fcntl
import os
import pty
import struct
import subprocess
import sys
import termios


def main():
    transcript, command = sys.argv[1], sys.argv[2:]
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 120, 0, 0))
    child = subprocess.Popen(command, stderr=slave)
    os.close(slave)
    drawn = []
    while True:
        try:
            data = os.read(master, 65536)
        except OSError:  # EIO: the last writer closed the terminal
            break
        if not data:
            break
        drawn.append(data)
    code = child.wait()
    with open(transcript, "wb") as out:
        out.write(b"".join(drawn))
    sys.exit(code)


if __name__ == "__main__":
    main()
