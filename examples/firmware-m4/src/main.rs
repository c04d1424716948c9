//! The firmware image for QEMU's `mps2-an386` (Cortex-M4F): replays the recorded balance stream
//! through the firmware loop in f32 and prints one line per control step and a summary line
//! through semihosting, exactly as `src/bin/host.rs` does on the host.
//!
//! Exit codes (through semihosting): 0 after the summary; 1 on a panic (panic-semihosting);
//! [`HARDFAULT_EXIT`] from the HardFault handler. Features: `trace` replays only
//! [`TRACE_STEPS`] steps and prints only the summary (for the instruction trace); `fault-test`
//! and `panic-test` fault or panic before the loop starts, to prove the non-zero paths.
//!
//! One control step is bracketed by calls to [`sb_step_begin`] and [`sb_step_end`]: two
//! distinct `#[inline(never)]` functions whose addresses the instruction count looks up in the
//! ELF symbol table (`tools/trace_count.py`).
#![cfg_attr(target_arch = "arm", no_std, no_main)]

#[cfg(target_arch = "arm")]
#[path = "generated/mod.rs"]
mod generated;

#[cfg(target_arch = "arm")]
mod image {
    use core::fmt::{self, Write};
    use core::ptr::{addr_of_mut, write_volatile};

    use cortex_m_rt::{ExceptionFrame, entry, exception};
    use cortex_m_semihosting::debug::{self, EXIT_SUCCESS};
    use cortex_m_semihosting::hio::{self, HostStream};
    use firmware_m4::{FirmwareLoop, Hooks, Output, replay, write_step_line};
    use panic_semihosting as _;

    use crate::generated::{gains::SETUP, stream::STREAM};

    /// Exit code of the HardFault handler (panics exit with 1, success with 0).
    pub const HARDFAULT_EXIT: usize = 3;
    /// Steps replayed by the `trace` build.
    pub const TRACE_STEPS: usize = 40;

    // Volatile stores to two different words: a side effect LLVM cannot drop (a plain store to a
    // never-read static is removed, and the call of the then-empty marker with it), and two
    // different bodies, so the markers are not merged.
    static mut STEP_BEGIN: u32 = 0;
    static mut STEP_END: u32 = 0;

    /// Marker: control step `k` starts (the instruction count starts at this function's entry).
    #[inline(never)]
    #[unsafe(no_mangle)]
    pub extern "C" fn sb_step_begin(k: u32) {
        // SAFETY: single-threaded; nothing else references the marker words.
        unsafe { write_volatile(addr_of_mut!(STEP_BEGIN), k) }
    }

    /// Marker: control step `k` has ended (the count stops at this function's entry).
    #[inline(never)]
    #[unsafe(no_mangle)]
    pub extern "C" fn sb_step_end(k: u32) {
        // SAFETY: single-threaded; nothing else references the marker words.
        unsafe { write_volatile(addr_of_mut!(STEP_END), k) }
    }

    /// One output line, written to the host with a single semihosting call.
    struct Line {
        buf: [u8; 128],
        len: usize,
    }

    impl Write for Line {
        fn write_str(&mut self, s: &str) -> fmt::Result {
            let end = self.len + s.len();
            let dst = self.buf.get_mut(self.len..end).ok_or(fmt::Error)?;
            dst.copy_from_slice(s.as_bytes());
            self.len = end;
            Ok(())
        }
    }

    fn emit(out: &mut HostStream, f: impl FnOnce(&mut Line) -> fmt::Result) {
        let mut line = Line { buf: [0; 128], len: 0 };
        // A line that does not fit is a bug in the format, not a run-time condition.
        f(&mut line).and_then(|()| line.write_char('\n')).expect("output line fits 128 bytes");
        out.write_all(&line.buf[..line.len]).expect("semihosting write");
    }

    struct Semihosting {
        out: HostStream,
        print_steps: bool,
    }

    impl Hooks for Semihosting {
        fn before_step(&mut self, k: usize) {
            sb_step_begin(k as u32);
        }

        fn after_step(&mut self, k: usize, output: &Output<f32>) {
            sb_step_end(k as u32);
            if self.print_steps {
                emit(&mut self.out, |l| write_step_line(l, k, output));
            }
        }
    }

    /// SYS_EXIT_EXTENDED (0x20) with ADP_Stopped_ApplicationExit: QEMU exits with `code`.
    fn exit_with(code: usize) -> ! {
        const SYS_EXIT_EXTENDED: usize = 0x20;
        const ADP_STOPPED_APPLICATION_EXIT: usize = 0x2_0026;
        // SAFETY: a semihosting call with a valid two-word parameter block.
        unsafe {
            cortex_m_semihosting::syscall(SYS_EXIT_EXTENDED, &[ADP_STOPPED_APPLICATION_EXIT, code]);
        }
        loop {
            cortex_m::asm::bkpt();
        }
    }

    #[entry]
    fn main() -> ! {
        if cfg!(feature = "fault-test") {
            cortex_m::asm::udf(); // Permanently undefined: UsageFault, escalated to HardFault.
        }
        if cfg!(feature = "panic-test") {
            panic!("panic-test: deliberate panic");
        }
        let trace = cfg!(feature = "trace");
        let mut fw = FirmwareLoop::<f32>::new(&SETUP).expect("the generated setup is valid");
        let out = hio::hstdout().expect("semihosting stdout");
        let mut hooks = Semihosting { out, print_steps: !trace };
        let steps = if trace { TRACE_STEPS } else { usize::MAX };
        let summary = replay(&mut fw, &STREAM, steps, &mut hooks);
        emit(&mut hooks.out, |l| write!(l, "{summary}"));
        debug::exit(EXIT_SUCCESS);
        exit_with(0)
    }

    #[exception]
    unsafe fn HardFault(_frame: &ExceptionFrame) -> ! {
        exit_with(HARDFAULT_EXIT)
    }
}

#[cfg(not(target_arch = "arm"))]
fn main() {
    eprintln!("the firmware image only builds for thumbv7em-none-eabihf; on the host run `--bin host`");
    std::process::exit(2);
}
