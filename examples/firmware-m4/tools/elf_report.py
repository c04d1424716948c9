#!/usr/bin/env python3
"""Section sizes of the firmware ELF and instructions per control step from a QEMU trace.

    elf_report.py sizes ELF              -> one line: text=<bytes> rodata=<bytes> data=<bytes> bss=<bytes>
    elf_report.py count ELF TRACE [SKIP] -> one line: steps=<n> min=<i> mean=<f> max=<i> (first SKIP steps dropped)

`count` reads a log of `qemu-system-arm -singlestep -d exec,nochain -icount shift=0`, one line per
executed instruction, `Trace 0: 0x<host> [<flags>/<pc>/<..>/<..>] <symbol>`, and counts the lines
from each entry into `sb_step_begin` up to (not including) the next entry into `sb_step_end`: the
instructions of one control step plus the marker call itself (a handful). Addresses come from the
ELF symbol table (Thumb bit cleared), so no binutils are needed.
"""

import struct
import sys


def read_elf(path):
    """(sections {name: (addr, size, type)}, symbols {name: addr}) of a 32-bit little-endian ELF."""
    data = open(path, "rb").read()
    if data[:4] != b"\x7fELF" or data[4] != 1 or data[5] != 1:
        sys.exit(f"{path}: not a 32-bit little-endian ELF")
    shoff, = struct.unpack_from("<I", data, 0x20)
    shentsize, shnum, shstrndx = struct.unpack_from("<HHH", data, 0x2E)
    headers = [struct.unpack_from("<IIIIIIIIII", data, shoff + i * shentsize) for i in range(shnum)]
    strtab_off = headers[shstrndx][4]

    def name_at(base, off):
        end = data.index(b"\0", base + off)
        return data[base + off:end].decode()

    sections, symbols = {}, {}
    for h in headers:
        name, stype, _flags, addr, offset, size, link, _info, _align, entsize = h
        sections[name_at(strtab_off, name)] = (addr, size, stype)
        if stype == 2:  # SHT_SYMTAB
            names = headers[link][4]
            for i in range(size // entsize):
                st_name, st_value, _size, _info, _other, _shndx = struct.unpack_from("<IIIBBH", data, offset + i * entsize)
                if st_name:
                    symbols[name_at(names, st_name)] = st_value & ~1
    return sections, symbols


def sizes(elf):
    sections, _ = read_elf(elf)
    size = lambda n: sections.get(n, (0, 0, 0))[1]
    print(f"text={size('.text')} rodata={size('.rodata')} data={size('.data')} bss={size('.bss')}")


def count(elf, trace, skip=0):
    _, symbols = read_elf(elf)
    try:
        begin, end = symbols["sb_step_begin"], symbols["sb_step_end"]
    except KeyError as e:
        sys.exit(f"{elf}: no symbol {e} (build with the markers)")
    counts, current, previous_pc = [], None, None
    with open(trace) as f:
        for line in f:
            if not line.startswith("Trace"):
                continue
            pc = int(line.split("[", 1)[1].split("/", 2)[1], 16)
            # Entry into a marker: its first instruction, reached from elsewhere.
            if pc == begin and previous_pc != begin:
                current = 0
            elif pc == end and current is not None:
                counts.append(current)
                current = None
            if current is not None:
                current += 1
            previous_pc = pc
    counts = counts[skip:]
    if not counts:
        sys.exit(f"{trace}: no complete step between sb_step_begin and sb_step_end")
    print(f"steps={len(counts)} min={min(counts)} mean={sum(counts) / len(counts):.0f} max={max(counts)}")


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "sizes":
        sizes(sys.argv[2])
    elif len(sys.argv) in (4, 5) and sys.argv[1] == "count":
        count(sys.argv[2], sys.argv[3], int(sys.argv[4]) if len(sys.argv) == 5 else 0)
    else:
        sys.exit(__doc__)
