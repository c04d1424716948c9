//! The firmware image for QEMU's `mps2-an386` (Cortex-M4F, 25 MHz peripherals): the control
//! loop as the robot runs it, from interrupts (issue 17).
//!
//! | context | priority | started by | does |
//! |---|---|---|---|
//! | `TIMER1` handler (edge capture) | 0, highest | CMSDK APB timer 1, one-shot at the next recorded edge | pushes the edge's captured tick into its encoder's queue (sb-estim `edge_queue`) |
//! | `TIMER0` handler (control) | 0x80 | CMSDK APB timer 0, every 10 ms | the control step: drains the queues up to its sampling instant, estimates, commands, checks its deadline, queues the step's telemetry frame |
//! | thread mode (`main`) | — | reset | encodes the queued frames (CRC) and sends them over UART0, sleeps (`wfi`) |
//!
//! The edge ISR preempts the control step, so edges arrive between and during steps. The step
//! samples at its tick minus [`SAMPLE_GUARD_TICKS`] and takes only the edges captured up to that
//! instant; the rest stay queued. Its commands are therefore the host replay's
//! (`src/bin/host.rs`) bit for bit, whatever the interrupts' timing.
//!
//! **Plain cortex-m-rt handlers, no RTIC.** Three contexts share two things, the edge queues
//! and the frame queue, and both are lock-free single-producer single-consumer queues: no
//! critical section is taken anywhere after start-up, and nothing an ISR needs is behind a lock
//! the other holds. Each handler owns its state (a `static` that only it touches once `main`
//! has initialised it, before unmasking the interrupt). RTIC 2 would check that ownership at
//! compile time, at the price of a framework and its macros for two tasks; the pattern here
//! ports to any RTOS or bare-metal project as is.
//!
//! **What runs around the step**: the IMU timeout and the encoder watchdogs (in
//! `FirmwareLoop`), a queue overflow (a dropped edge), and the deadline: a step that has not
//! written its command when the next tick arrives has overrun; its command is replaced by the
//! safe one and the fault latched. Each is flagged in the frame and ends in the safe command.
//!
//! Output: UART0 carries one 144-byte telemetry frame per step (sb-control `telemetry`); QEMU
//! writes it to a file (`-serial file:…`). Semihosting carries two lines at the end: the summary
//! (the same as the host's) and the timing line (overruns, edges during steps, queue high-water
//! marks, stack high-water mark), then exits 0. A panic exits 1, a HardFault 3, an invalid setup 4.
//!
//! Features (test images): `overflow-test` floods the tread queue at step [`FAULT_STEP`];
//! `imu-timeout-test` stops the IMU from step [`FAULT_STEP`]; `overrun-test` makes step
//! [`FAULT_STEP`] run 20 ms; `fault-test` and `panic-test` fault or panic at start-up.
//!
//! Markers for the instruction count (`tools/elf_report.py`): `sb_step_begin`,
//! `sb_command_out`, `sb_step_end` in the control step and `sb_edge_isr_end` at the end of the
//! edge ISR, distinct `#[inline(never)]` functions found by their ELF symbols.
#![cfg_attr(target_arch = "arm", no_std, no_main)]

#[cfg(target_arch = "arm")]
#[path = "generated/mod.rs"]
mod generated;

#[cfg(target_arch = "arm")]
mod image {
    use core::ptr::{addr_of, addr_of_mut, read_volatile, write_volatile};
    use core::sync::atomic::{AtomicBool, AtomicU32, Ordering};

    use cortex_m::peripheral::NVIC;
    use cortex_m::interrupt::InterruptNumber;
    use cortex_m_rt::{ExceptionFrame, entry, exception};
    use cortex_m_semihosting::hio;
    use firmware_m4::{CaptureQueues, FirmwareLoop, Line, QUEUE_SLOTS, SAMPLE_GUARD_TICKS, Summary, EncoderId};
    use heapless::spsc::{Consumer, Producer, Queue};
    use sb_control::Reference;
    use sb_control::telemetry::Frame;
    use sb_estim::edge_queue::{EdgeProducer, EdgeQueue};

    use crate::generated::{gains::SETUP, stream::STREAM};

    /// Exit code of the HardFault handler (panics exit with 1, success with 0).
    pub const HARDFAULT_EXIT: usize = 3;
    /// Exit code when the generated setup is rejected.
    pub const SETUP_EXIT: usize = 4;
    /// The step at which the fault-injection images inject their fault.
    pub const FAULT_STEP: u32 = 150;
    /// Bytes of stack painted below the initial stack pointer for the high-water measurement.
    const STACK_PAINT_BYTES: usize = 16 * 1024;
    const PAINT: u32 = 0xA5A5_A5A5;

    // --- The mps2-an386 peripherals (QEMU hw/arm/mps2.c; CMSDK TRM, ARM DDI0479C) -----------

    // The CMSDK timers and UARTs run at 25 MHz: 5/8 of the 40 MHz capture clock.
    /// Control period in timer ticks (10 ms).
    const PERIOD_TICKS: u32 = 250_000;
    const TIMER0_BASE: usize = 0x4000_0000; // CMSDK APB timer 0, IRQ 8: the control tick
    const TIMER1_BASE: usize = 0x4000_1000; // CMSDK APB timer 1, IRQ 9: the edge replay
    const DUALTIMER: usize = 0x4000_2000; // CMSDK dual timer, timer 1: the free-running clock
    const UART0: usize = 0x4000_4000;
    // Timer registers: CTRL (bit 0 enable, bit 3 interrupt enable), VALUE, RELOAD, INTSTATUS (W1C).
    const CTRL: usize = 0x0;
    const VALUE: usize = 0x4;
        const INTSTATUS: usize = 0xC;
    const TIMER_RUN_IRQ: u32 = 0b1001;

    fn reg(addr: usize) -> *mut u32 {
        addr as *mut u32
    }
    fn write(addr: usize, v: u32) {
        // SAFETY: `addr` is one of the memory-mapped registers above.
        unsafe { write_volatile(reg(addr), v) }
    }
    fn read(addr: usize) -> u32 {
        // SAFETY: as in `write`.
        unsafe { read_volatile(reg(addr)) }
    }

    /// The free-running clock [25 MHz ticks since start-up]: the dual timer counting down from
    /// 2³² − 1 (it wraps after 171 s, beyond any run here).
    fn clock() -> u32 {
        u32::MAX.wrapping_sub(read(DUALTIMER + VALUE))
    }

    #[derive(Clone, Copy)]
    enum Irq {
        Timer0 = 8,
        Timer1 = 9,
    }
    // SAFETY: 8 and 9 are the mps2-an386 interrupt numbers of CMSDK timers 0 and 1.
    unsafe impl InterruptNumber for Irq {
        fn number(self) -> u16 {
            self as u16
        }
    }

    /// The device part of the vector table (cortex-m-rt `device` feature): IRQs 0..=9.
    #[repr(C)]
    pub struct Vector {
        handler: unsafe extern "C" fn(),
    }
    unsafe extern "C" {
        fn DefaultHandler();
    }
    #[unsafe(link_section = ".vector_table.interrupts")]
    #[unsafe(no_mangle)]
    pub static __INTERRUPTS: [Vector; 10] = [
        Vector { handler: DefaultHandler }, // 0 UART0 RX
        Vector { handler: DefaultHandler }, // 1 UART0 TX
        Vector { handler: DefaultHandler }, // 2 UART1 RX
        Vector { handler: DefaultHandler }, // 3 UART1 TX
        Vector { handler: DefaultHandler }, // 4 UART2 RX
        Vector { handler: DefaultHandler }, // 5 UART2 TX
        Vector { handler: DefaultHandler }, // 6 GPIO0
        Vector { handler: DefaultHandler }, // 7 GPIO1
        Vector { handler: TIMER0 },         // 8 timer 0
        Vector { handler: TIMER1 },         // 9 timer 1
    ];

    // --- Markers for the instruction count --------------------------------------------------

    // Volatile stores to distinct words: side effects LLVM cannot drop, and distinct bodies, so
    // the markers are neither removed nor merged.
    static mut MARKS: [u32; 4] = [0; 4];
    macro_rules! marker {
        ($name:ident, $i:expr) => {
            #[inline(never)]
            #[unsafe(no_mangle)]
            pub extern "C" fn $name(v: u32) {
                // SAFETY: a plain word store; nothing reads the markers.
                unsafe { write_volatile(addr_of_mut!(MARKS[$i]), v) }
            }
        };
    }
    marker!(sb_step_begin, 0);
    marker!(sb_command_out, 1);
    marker!(sb_step_end, 2);
    marker!(sb_edge_isr_end, 3);

    // --- State owned by each context --------------------------------------------------------

    const FRAME_SLOTS: usize = 8;

    static mut TREAD_QUEUE: EdgeQueue<QUEUE_SLOTS> = EdgeQueue::new();
    static mut MOTOR_QUEUE: EdgeQueue<QUEUE_SLOTS> = EdgeQueue::new();
    /// Frames from the control ISR to the sender in thread mode, which encodes them (the CRC
    /// costs ~1000 instructions, kept out of the step).
    static mut FRAMES: Queue<Frame, FRAME_SLOTS> = Queue::new();

    /// Owned by the edge ISR once `main` has set it up.
    struct EdgeIsr {
        tread: EdgeProducer<'static>,
        motor: EdgeProducer<'static>,
        next: usize,
        /// Clock reading that corresponds to capture tick 0 of the stream.
        origin: u32,
        flooded: bool,
        during_steps: u32,
    }

    /// Owned by the control ISR once `main` has set it up.
    struct ControlIsr {
        fw: FirmwareLoop<f32>,
        queues: CaptureQueues<'static>,
        frames: Producer<'static, Frame>,
        reference: Reference<f32>,
        /// Clock reading at start-up (tick k is at `tick_time(origin, k)`).
        origin: u32,
        summary: Summary,
        k: u32,
        overruns: u32,
        frames_dropped: u32,
        queue_high_water: [u32; 2],
        /// The command as the motor driver would get it (u₁, u₂ bit patterns).
        pwm: [u32; 2],
    }

    static mut EDGE_ISR: Option<EdgeIsr> = None;
    static mut CONTROL_ISR: Option<ControlIsr> = None;
    /// Steps finished (the control ISR writes, `main` reads).
    static STEPS_DONE: AtomicU32 = AtomicU32::new(0);
    /// A control step is running (the edge ISR counts the edges it queues meanwhile).
    static IN_STEP: AtomicBool = AtomicBool::new(false);

    /// Steps the image runs: the whole recorded stream.
    fn steps() -> u32 {
        STREAM.steps.len() as u32
    }

    /// The clock reading at which the edge with capture tick `tick` (40 MHz) is replayed: the
    /// stream's sampling instant k·400 000 maps to control tick k (`tick_time`) minus the guard.
    /// (25 MHz = 40 MHz · 5/8: a multiply and a shift, no 64-bit division.)
    fn fire_time(origin: u32, tick: u64) -> u32 {
        const GUARD: u64 = SAMPLE_GUARD_TICKS * 5 / 8;
        let at = ((tick * 5) >> 3) + u64::from(PERIOD_TICKS - 1) - GUARD;
        origin.wrapping_add(at as u32)
    }

    /// The clock reading of control tick `k`: one period after start-up, then every period.
    fn tick_time(origin: u32, k: u32) -> u32 {
        origin.wrapping_add(PERIOD_TICKS - 1).wrapping_add(k.wrapping_mul(PERIOD_TICKS))
    }

    /// Arms a one-shot timer (RELOAD 0) to fire at clock reading `at` (at once if that is past).
    ///
    /// Both timers run one-shot from the free-running clock's absolute schedule rather than
    /// periodic: QEMU's periodic reload loses a period now and then when the idle CPU's
    /// virtual clock jumps to the next deadline (`-icount …,sleep=off`, measured: 128 of 300
    /// ticks lost), and an absolute schedule cannot drift on a real board either.
    fn arm(timer: usize, at: u32) {
        let wait = at.wrapping_sub(clock()) as i32;
        write(timer + VALUE, wait.max(1) as u32);
    }

    /// Timer 1: replays every edge whose time has come, then arms itself for the next one.
    #[unsafe(no_mangle)]
    pub unsafe extern "C" fn TIMER1() {
        write(TIMER1_BASE + INTSTATUS, 1);
        // SAFETY: only this handler touches EDGE_ISR after `main` set it (before unmasking).
        let Some(s) = (unsafe { (*addr_of_mut!(EDGE_ISR)).as_mut() }) else { return };
        let mut pushed = 0;
        let in_step = IN_STEP.load(Ordering::Relaxed);
        while let Some(e) = STREAM.edges.get(s.next) {
            if (clock().wrapping_sub(fire_time(s.origin, e.tick)) as i32) < 0 {
                break;
            }
            match e.encoder {
                EncoderId::TreadShaft => s.tread.push(e.edge()),
                EncoderId::TreadMotor => s.motor.push(e.edge()),
            };
            s.next += 1;
            pushed += 1;
            if cfg!(feature = "overflow-test") && !s.flooded && STEPS_DONE.load(Ordering::Relaxed) >= FAULT_STEP {
                // Edges faster than the consumer drains: a queue's worth and more at once.
                s.flooded = true;
                for _ in 0..2 * QUEUE_SLOTS {
                    s.tread.push(e.edge());
                }
            }
        }
        if in_step {
            s.during_steps += pushed;
        }
        match STREAM.edges.get(s.next) {
            Some(e) => arm(TIMER1_BASE, fire_time(s.origin, e.tick)),
            None => write(TIMER1_BASE + CTRL, 0),
        }
        sb_edge_isr_end(pushed);
    }

    /// Timer 0: one control step.
    #[unsafe(no_mangle)]
    pub unsafe extern "C" fn TIMER0() {
        write(TIMER0_BASE + INTSTATUS, 1);
        // SAFETY: only this handler touches CONTROL_ISR after `main` set it (before unmasking);
        // `main` reads it again only after masking this interrupt.
        let Some(s) = (unsafe { (*addr_of_mut!(CONTROL_ISR)).as_mut() }) else { return };
        let k = s.k;
        if k >= steps() {
            return;
        }
        // Arm the one-shot for the next tick, on the free-running clock's absolute schedule.
        arm(TIMER0_BASE, tick_time(s.origin, k + 1));
        IN_STEP.store(true, Ordering::Relaxed);
                sb_step_begin(k);
        let now = u64::from(k) * STREAM.ticks_per_step;
        let stale = cfg!(feature = "imu-timeout-test") && k >= FAULT_STEP;
        let imu = if stale { None } else { STREAM.steps.get(k as usize).map(|step| step.imu) };
        for (hw, q) in s.queue_high_water.iter_mut().zip([&s.queues.tread_shaft, &s.queues.tread_motor]) {
            *hw = (*hw).max(q.len() as u32);
        }
        let mut out = s.fw.control_step(&mut s.queues, imu, now);
        if cfg!(feature = "overrun-test") && k == FAULT_STEP {
            let start = clock();
            while clock().wrapping_sub(start) < 2 * PERIOD_TICKS {}
        }
        // The deadline: the next tick must not have come yet when the command goes out.
        if read(TIMER0_BASE + INTSTATUS) & 1 != 0 {
            s.fw.deadline_missed(&mut out);
            s.overruns += 1;
        }
        sb_command_out(k);
        s.pwm = [out.command.u[0].to_bits(), out.command.u[1].to_bits()];
        // SAFETY: a volatile read of our own field: keeps the "motor write" from being elided.
        let _ = unsafe { read_volatile(addr_of!(s.pwm)) };

        if s.frames.enqueue(out.frame(k, now, &s.reference)).is_err() {
            s.frames_dropped += 1;
        }
        s.summary.add(&out);
        s.k = k + 1;
        STEPS_DONE.store(k + 1, Ordering::Release);
        sb_step_end(k);
        IN_STEP.store(false, Ordering::Relaxed);
    }

    // --- Thread mode ------------------------------------------------------------------------

    fn uart_send(bytes: &[u8]) {
        for &b in bytes {
            while read(UART0 + 0x4) & 1 != 0 {} // STATE.TXFULL
            write(UART0, u32::from(b));
        }
    }

    fn print(line: &Line) {
        if let Ok(mut out) = hio::hstdout() {
            let _ = out.write_all(line.as_bytes());
            let _ = out.write_all(b"\n");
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

    unsafe extern "C" {
        /// Top of the stack (cortex-m-rt's `link.x`).
        static _stack_start: u32;
    }

    /// Builds the loop and hands each context its state (before any interrupt is unmasked).
    /// Its own function, not inlined: the loop is built on this frame's stack and moved into
    /// the statics, and that frame is gone before the interrupts run on top of `main`'s.
    #[inline(never)]
    fn init() -> (u32, Consumer<'static, Frame>) {
    let Ok(fw) = FirmwareLoop::<f32>::new(&SETUP) else { exit_with(SETUP_EXIT) };
    let reference = *fw.reference();
    // SAFETY: the queues are split once, here, before any interrupt that uses them is
    // unmasked; each end then lives in exactly one context.
    let (tread_p, tread_c) = unsafe { (*addr_of_mut!(TREAD_QUEUE)).split() };
    let (motor_p, motor_c) = unsafe { (*addr_of_mut!(MOTOR_QUEUE)).split() };
    let (frames_p, frames_c): (Producer<'static, Frame>, Consumer<'static, Frame>) =
        unsafe { (*addr_of_mut!(FRAMES)).split() };

    write(UART0 + 0x10, 16); // BAUDDIV (QEMU needs >= 16 to call the rate valid)
    write(UART0 + 0x8, 1); // CTRL.TX_EN
    // The free-running clock: dual timer 1, 32-bit, free-running, no interrupt.
    write(DUALTIMER, u32::MAX); // LOAD (sets the value too)
    write(DUALTIMER + 0x8, 0x82); // CONTROL: enable, 32-bit
    let origin = clock();
    // SAFETY: the interrupts are still masked in the NVIC; nothing else runs.
    unsafe {
        *addr_of_mut!(EDGE_ISR) =
            Some(EdgeIsr { tread: tread_p, motor: motor_p, next: 0, origin, flooded: false, during_steps: 0 });
        *addr_of_mut!(CONTROL_ISR) = Some(ControlIsr {
            fw,
            queues: CaptureQueues { tread_shaft: tread_c, tread_motor: motor_c },
            frames: frames_p,
            reference,
            origin,
            summary: Summary::default(),
            k: 0,
            overruns: 0,
            frames_dropped: 0,
            queue_high_water: [0; 2],
            pwm: [0; 2],
        });
    }
    (origin, frames_c)
    }

    #[entry]
    fn main() -> ! {
        // Paint the stack below us; what is still paint at the end was never used.
        let sp = cortex_m::register::msp::read() as usize;
        let (paint_lo, paint_hi) = (sp - STACK_PAINT_BYTES, sp - 256);
        for a in (paint_lo..paint_hi).step_by(4) {
            // SAFETY: free stack below the current frame (4 MiB of RAM, nothing lives there).
            unsafe { write_volatile(a as *mut u32, PAINT) }
        }
        if cfg!(feature = "fault-test") {
            cortex_m::asm::udf(); // Permanently undefined: UsageFault, escalated to HardFault.
        }
        if cfg!(feature = "panic-test") {
            panic!("panic-test: deliberate panic");
        }
        let (origin, mut frames_c) = init();
        // Both timers one-shot (RELOAD stays 0): timer 1 at the first edge, timer 0 at tick 0.
        if let Some(e) = STREAM.edges.first() {
            arm(TIMER1_BASE, fire_time(origin, e.tick));
            write(TIMER1_BASE + CTRL, TIMER_RUN_IRQ);
        }
        arm(TIMER0_BASE, tick_time(origin, 0));
        write(TIMER0_BASE + CTRL, TIMER_RUN_IRQ);
        // SAFETY: priorities are set before unmasking; the handlers' state is initialised.
        unsafe {
            let mut nvic = cortex_m::Peripherals::steal().NVIC;
            nvic.set_priority(Irq::Timer1, 0x00);
            nvic.set_priority(Irq::Timer0, 0x80);
            NVIC::unmask(Irq::Timer1);
            NVIC::unmask(Irq::Timer0);
        }

        loop {
            while let Some(frame) = frames_c.dequeue() {
                uart_send(&frame.encode());
            }
            if STEPS_DONE.load(Ordering::Acquire) >= steps() && !frames_c.ready() {
                break;
            }
            cortex_m::asm::wfi();
        }
        NVIC::mask(Irq::Timer0);
        NVIC::mask(Irq::Timer1);
        write(TIMER0_BASE + CTRL, 0);
        write(TIMER1_BASE + CTRL, 0);
        let elapsed = clock().wrapping_sub(origin);

        let mut untouched = paint_lo;
        // SAFETY: reading back the painted words.
        while untouched < paint_hi && unsafe { read_volatile(untouched as *const u32) } == PAINT {
            untouched += 4;
        }
        // Only the symbol's address is taken.
        let top = addr_of!(_stack_start) as usize;
        let stack_used = (top - untouched) as u32;
        // SAFETY: both interrupts are masked and their timers stopped.
        let (control, edges) = unsafe { ((*addr_of!(CONTROL_ISR)).as_ref(), (*addr_of!(EDGE_ISR)).as_ref()) };
        let (Some(c), Some(e)) = (control, edges) else { exit_with(SETUP_EXIT) };
        let mut summary = c.summary;
        summary.rejected_edges = c.fw.rejected_edges();
        let mut line = Line::default();
        summary.write(&mut line);
        print(&line);
        let mut line = Line::default();
        for (name, v) in [
            ("timing overruns=", c.overruns),
            (" edges_during_steps=", e.during_steps),
            (" edges_replayed=", e.next as u32),
            (" queue_high_water=", c.queue_high_water[0].max(c.queue_high_water[1])),
            (" frames_dropped=", c.frames_dropped),
            (" stack_high_water=", stack_used),
            (" clock_ticks=", elapsed),
        ] {
            line.text(name);
            line.dec(v);
        }
        print(&line);
        exit_with(0)
    }

    #[exception]
    unsafe fn HardFault(_frame: &ExceptionFrame) -> ! {
        exit_with(HARDFAULT_EXIT)
    }

    /// A panic prints one fixed line and exits 1 (no message formatting: the image carries no
    /// `core::fmt` machinery).
    #[panic_handler]
    fn panic(_: &core::panic::PanicInfo<'_>) -> ! {
        if let Ok(mut out) = hio::hstdout() {
            let _ = out.write_all(b"panic\n");
        }
        exit_with(1)
    }
}

#[cfg(not(target_arch = "arm"))]
fn main() {
    eprintln!("the firmware image only builds for thumbv7em-none-eabihf; on the host run `--bin host`");
    std::process::exit(2);
}
