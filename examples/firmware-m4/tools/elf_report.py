#!/usr/bin/env python3
"""Section sizes of the firmware ELF and instructions per control step from a QEMU trace.

    elf_report.py sizes ELF              -> one line: text=<bytes> rodata=<bytes> data=<bytes> bss=<bytes>
    elf_report.py count ELF TRACE [SKIP] -> one line: steps=<n> step_min=… step_mean=… step_max=…
                                            handler_… latency_… edge_isr_… (first SKIP steps dropped)

`count` reads a log of `qemu-system-arm -singlestep -d exec,nochain -icount …`, one line per
executed instruction, `Trace 0: 0x<host> [<flags>/<pc>/<..>/<..>] <symbol>`, and attributes each
line to the control ISR or the edge ISR by the handlers' entries and the markers (see `count`).
Addresses come from the ELF symbol table (Thumb bit cleared), so no binutils are needed.
"""

import struct
import sys


def read_elf(path):
    """(sections {name: (addr, size, type)}, symbols {name: (addr, size)}) of a 32-bit
    little-endian ELF (addresses with the Thumb bit cleared)."""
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
                st_name, st_value, st_size, _info, _other, _shndx = struct.unpack_from("<IIIBBH", data, offset + i * entsize)
                if st_name:
                    symbols[name_at(names, st_name)] = (st_value & ~1, st_size)
    return sections, symbols


def sizes(elf):
    sections, _ = read_elf(elf)
    size = lambda n: sections.get(n, (0, 0, 0))[1]
    print(f"text={size('.text')} rodata={size('.rodata')} data={size('.data')} bss={size('.bss')}")


def count(elf, trace, skip=0):
    """Instruction counts of the interrupt-driven image, from its QEMU trace.

    Contexts are told apart by the handlers' entry addresses and the markers: `TIMER0` (the
    control ISR) runs until `sb_step_end`, `TIMER1` (the edge ISR) until `sb_edge_isr_end`, which
    may preempt it. Per control step it reports:
      step     sb_step_begin -> sb_step_end, the edge ISR's instructions left out;
      drain    of those, the instructions in `EdgeConsumer::drain_until` (taking the step's edges
               from the queues into the estimators: grows with the edges);
      control  sb_step_begin -> sb_command_out minus the drain: readings, filter, controller,
               deadline check (what issue 12 budgets);
      telemetry sb_command_out -> sb_step_end: the frame, the summary;
      handler  TIMER0 entry -> sb_step_end, the edge ISR's instructions left out;
      latency  TIMER0 entry -> sb_command_out, the edge ISR's instructions included (what the
               command really waits for; the hardware's exception entry, 12 cycles, is not an
               instruction and is not counted);
    and per edge-ISR run its instructions (entry -> sb_edge_isr_end).
    """
    _, sized = read_elf(elf)
    symbols = {name: addr for name, (addr, _) in sized.items()}
    # The queue drain (with the estimators' push_edge inlined into it): the edges' share of a step.
    drains = [(a, a + n) for name, (a, n) in sized.items() if "drain_until" in name]
    try:
        t0, t1 = symbols["TIMER0"], symbols["TIMER1"]
        begin, out, end, isr_end = (symbols[n] for n in ("sb_step_begin", "sb_command_out", "sb_step_end", "sb_edge_isr_end"))
    except KeyError as e:
        sys.exit(f"{elf}: no symbol {e} (build with the markers)")
    steps, handlers, latencies, isrs, drained, to_out = [], [], [], [], [], []
    drain_n = 0
    in_edge = in_ctrl = in_step = lat_open = False
    edge_n = ctrl_n = step_n = lat_n = 0
    previous_pc = None
    with open(trace) as f:
        for line in f:
            if not line.startswith("Trace"):
                continue
            pc = int(line.split("[", 1)[1].split("/", 2)[1], 16)
            if pc == t1 and previous_pc != t1:
                in_edge, edge_n = True, 0
            elif pc == t0 and previous_pc != t0:
                in_ctrl, in_step, lat_open = True, False, True
                ctrl_n = lat_n = 0
            if in_edge:
                edge_n += 1
                if in_ctrl and lat_open:
                    lat_n += 1
                if pc == isr_end:
                    isrs.append(edge_n)
                    in_edge = False
            elif in_ctrl:
                ctrl_n += 1
                if lat_open:
                    lat_n += 1
                if pc == begin:
                    in_step, step_n, drain_n = True, 0, 0
                if in_step:
                    step_n += 1
                    drain_n += any(lo <= pc < hi for lo, hi in drains)
                if pc == out and lat_open:
                    latencies.append(lat_n)
                    lat_open = False
                    to_out.append(step_n)
                if pc == end:
                    steps.append(step_n)
                    drained.append(drain_n)
                    handlers.append(ctrl_n)
                    in_ctrl = in_step = False
            previous_pc = pc
    steps, handlers, latencies, drained, to_out = steps[skip:], handlers[skip:], latencies[skip:], drained[skip:], to_out[skip:]
    control = [a - b for a, b in zip(to_out, drained)]
    telemetry = [a - b for a, b in zip(steps, to_out)]
    if not steps or not isrs:
        sys.exit(f"{trace}: no complete control step or edge ISR in the trace")
    stat = lambda name, v: f"{name}_min={min(v)} {name}_mean={sum(v) / len(v):.0f} {name}_max={max(v)}"
    print(f"steps={len(steps)} {stat('step', steps)} {stat('drain', drained)} {stat('control', control)} "
          f"{stat('telemetry', telemetry)} "
          f"{stat('handler', handlers)} {stat('latency', latencies)} "
          f"edge_isr_runs={len(isrs)} edge_isr_total={sum(isrs)} {stat('edge_isr', isrs)}")


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "sizes":
        sizes(sys.argv[2])
    elif len(sys.argv) in (4, 5) and sys.argv[1] == "count":
        count(sys.argv[2], sys.argv[3], int(sys.argv[4]) if len(sys.argv) == 5 else 0)
    else:
        sys.exit(__doc__)
