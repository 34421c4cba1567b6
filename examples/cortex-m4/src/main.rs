//! Renders \[a\] and \[aka\] (see the library) and prints, per utterance, the sample count, the
//! digest, the peak pressure and whether a guard tripped; then the digest of both.
//!
//! Built for `thumbv7em-none-eabihf` (the default of this crate, see `.cargo/config.toml`) it is
//! firmware for QEMU's mps2-an386 (a Cortex-M4F): it prints through semihosting, also counts the
//! instructions spent in the synthesizer by SysTick (under `-icount shift=0` the emulated clock
//! advances one step per executed instruction), and measures its peak stack. Built for the host
//! (`--target` of the host) it renders the same scores with the same code and prints the same
//! lines without the counts.

#![cfg_attr(target_os = "none", no_std, no_main)]

/// `name: samples=N digest=HEX peak_upa=N faulted=B`, the line both builds print.
macro_rules! utterance_line {
    ($print:ident, $name:expr, $r:expr $(, $extra:literal $(, $arg:expr)*)?) => {
        $print!(
            concat!("{}: samples={} digest={:016x} peak_upa={} faulted={}" $(, $extra)?),
            $name,
            $r.samples,
            $r.digest,
            // Micropascals, rounded: integers print the same everywhere.
            (libm::roundf($r.peak_pa * 1e6)) as u64,
            $r.faulted
            $($(, $arg)*)?
        )
    };
}

#[cfg(target_os = "none")]
mod firmware {
    use cortex_m::peripheral::SYST;
    use cortex_m::peripheral::syst::SystClkSource;
    use cortex_m_rt::entry;
    use cortex_m_semihosting::{debug, hprintln};
    use panic_semihosting as _;
    use tractus_acoustics::Synthesizer;
    use tractus_cortex_m4::{Clock, render_all, synthesizer};

    const RELOAD: u32 = 0x00FF_FFFF;
    const STACK_PAINT: u32 = 0x5AC7_5AC7;

    /// SysTick at the core clock, counting down from [`RELOAD`] and wrapping; no interrupt.
    /// `now` adds the ticks since the last read, so reads must come less than 2^24 ticks apart
    /// (about 670 M instructions; a block of synthesis is about a thousandth of that).
    struct SysTickClock {
        last: u32,
        total: u64,
    }

    impl SysTickClock {
        fn start(mut syst: SYST) -> Self {
            syst.set_clock_source(SystClkSource::Core);
            syst.set_reload(RELOAD);
            syst.clear_current();
            syst.enable_counter();
            SysTickClock {
                last: SYST::get_current(),
                total: 0,
            }
        }
    }

    impl Clock for SysTickClock {
        fn now(&mut self) -> u64 {
            let cur = SYST::get_current();
            self.total += u64::from(self.last.wrapping_sub(cur) & RELOAD);
            self.last = cur;
            self.total
        }
    }

    unsafe extern "C" {
        /// End of `.bss` and `.uninit`: the lowest address the stack may grow down to
        /// (cortex-m-rt's `link.x`).
        static __sheap: u32;
        /// Top of the stack (cortex-m-rt's `link.x`).
        static _stack_start: u32;
    }

    /// The free stack, from the end of the statics up to a little below the current stack
    /// pointer, as an address range.
    fn free_stack() -> (usize, usize) {
        let bottom = core::ptr::addr_of!(__sheap) as usize;
        let sp = cortex_m::register::msp::read() as usize;
        (bottom, sp - 256)
    }

    /// Fills the free stack with [`STACK_PAINT`].
    fn paint_stack() {
        let (bottom, top) = free_stack();
        let mut a = bottom;
        while a < top {
            // SAFETY: [bottom, top) lies between the statics and the live stack frames: memory
            // that nothing else uses, word-aligned (both ends are).
            #[allow(unsafe_code)]
            unsafe {
                core::ptr::write_volatile(a as *mut u32, STACK_PAINT)
            };
            a += 4;
        }
    }

    /// Bytes of stack ever used since [`paint_stack`]: from the top down to the lowest word
    /// that lost its paint. `None` when even the lowest word was overwritten (the stack reached
    /// the statics).
    fn stack_used() -> Option<usize> {
        let bottom = core::ptr::addr_of!(__sheap) as usize;
        let top = core::ptr::addr_of!(_stack_start) as usize;
        let mut a = bottom;
        while a < top {
            // SAFETY: as in `paint_stack`; reading a word of RAM.
            #[allow(unsafe_code)]
            let w = unsafe { core::ptr::read_volatile(a as *const u32) };
            if w != STACK_PAINT {
                break;
            }
            a += 4;
        }
        (a > bottom).then_some(top - a)
    }

    /// Runs exactly `2 * iterations` instructions (`iterations` ≥ 1): `subs` and `bne`, in a loop.
    #[inline(never)]
    fn spin(iterations: u32) {
        // SAFETY: a loop on one register; no memory, no stack.
        #[allow(unsafe_code)]
        unsafe {
            core::arch::asm!(
                "2:",
                "subs {0}, #1",
                "bne 2b",
                inout(reg) iterations => _,
                options(nomem, nostack),
            )
        };
    }

    #[entry]
    fn main() -> ! {
        let ok = run();
        debug::exit(if ok {
            debug::EXIT_SUCCESS
        } else {
            debug::EXIT_FAILURE
        });
        #[allow(clippy::empty_loop)]
        loop {}
    }

    /// The synthesizer, built (on this function's stack, which is free again when it returns)
    /// and moved into a static.
    #[inline(never)]
    fn make_synthesizer() -> Option<&'static mut Synthesizer> {
        let s = match synthesizer() {
            Ok(s) => s,
            Err(e) => {
                hprintln!("error: synthesizer: {e}");
                return None;
            }
        };
        cortex_m::singleton!(: Synthesizer = s)
    }

    fn run() -> bool {
        let Some(p) = cortex_m::Peripherals::take() else {
            hprintln!("error: peripherals taken");
            return false;
        };
        let mut clock = SysTickClock::start(p.SYST);

        // Instructions per SysTick tick, from a loop of known length.
        let n: u64 = 10_000_000;
        let t0 = clock.now();
        spin(n as u32);
        let cal_ticks = clock.now() - t0;
        let cal_insns = 2 * n;
        hprintln!("calibration: instructions={cal_insns} ticks={cal_ticks}");
        let insns = |ticks: u64| (ticks * cal_insns + cal_ticks / 2) / cal_ticks.max(1);

        let Some(synth) = make_synthesizer() else {
            return false;
        };
        // Painted after construction: the count is the stack of the synthesis itself.
        paint_stack();

        let summary = render_all(synth, &mut clock, |u, r| {
            let n = insns(r.ticks);
            utterance_line!(
                hprintln,
                u.name(),
                r,
                " instructions={} insns_per_sample={}",
                n,
                (n + r.samples as u64 / 2) / r.samples as u64
            );
        });
        let summary = match summary {
            Ok(s) => s,
            Err(e) => {
                hprintln!("error: score: {e}");
                return false;
            }
        };
        let mut ok = !summary.faulted;
        match stack_used() {
            Some(b) => hprintln!("stack_bytes={b}"),
            None => {
                hprintln!("error: the stack reached the statics");
                ok = false;
            }
        }
        hprintln!("digest={:016x}", summary.digest);
        ok
    }
}

#[cfg(not(target_os = "none"))]
fn main() -> std::process::ExitCode {
    use tractus_cortex_m4::{NoClock, render_all, synthesizer};
    let mut synth = match synthesizer() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: synthesizer: {e}");
            return std::process::ExitCode::FAILURE;
        }
    };
    let summary = render_all(&mut synth, &mut NoClock, |u, r| {
        utterance_line!(println, u.name(), r);
    });
    let summary = match summary {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: score: {e}");
            return std::process::ExitCode::FAILURE;
        }
    };
    println!("digest={:016x}", summary.digest);
    if summary.faulted {
        std::process::ExitCode::FAILURE
    } else {
        std::process::ExitCode::SUCCESS
    }
}
