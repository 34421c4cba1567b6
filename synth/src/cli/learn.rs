//! `tractus learn [--out core/src/forward/table.rs] [--acoustic-out
//! core/src/acoustic_goal/table.rs] [--check]`: learn the level-2 forward model (the tract
//! variables' response to the commands, [`crate::learn`]) and level 3's (the formants') from
//! runs of the plant and write the tables the core reads, or (`--check`) learn it again and compare it bit for bit with
//! the compiled-in table. Both print the held-out accuracy per tract variable. Exit codes: 0; 1
//! when `--check` finds a difference (the table is stale: re-run `tractus learn`); 2 for bad
//! arguments or a table that cannot be written (nothing is written then).

use crate::error::{Error, Result};
use crate::learn;
use crate::output;
use clap::Args as ClapArgs;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `tractus learn`.
#[derive(Clone, Debug, ClapArgs)]
pub struct Args {
    /// Where to write the generated table.
    #[arg(
        long = "out",
        value_name = "TABLE.rs",
        default_value = "core/src/forward/table.rs",
        conflicts_with = "check"
    )]
    pub out: PathBuf,
    /// Where to write level 3's generated table (the formants' model).
    #[arg(
        long = "acoustic-out",
        value_name = "TABLE.rs",
        default_value = "core/src/acoustic_goal/table.rs",
        conflicts_with = "check"
    )]
    pub acoustic_out: PathBuf,
    /// Learn again and compare with the compiled-in table; write nothing.
    #[arg(long)]
    pub check: bool,
}

/// Runs `tractus learn`, printing the report to `out`.
pub fn run(args: &Args, out: &mut dyn Write) -> Result<()> {
    let stdout_error = |e: std::io::Error| Error::io("<stdout>", e);
    // Opened before the runs, so that an unwritable place is refused before the work.
    let mut outs = output::Outputs::new(&[])?;
    let table = (!args.check).then(|| outs.add(&args.out)).transpose()?;
    let acoustic = (!args.check)
        .then(|| outs.add(&args.acoustic_out))
        .transpose()?;
    let start = std::time::Instant::now();
    let learned = learn::learn(&mut |_| {})?;
    out.write_all(learn::report(&learned).as_bytes())
        .map_err(stdout_error)?;
    if let (Some(id), Some(acoustic)) = (table, acoustic) {
        let cmd = format!("tractus learn --out {}", args.out.display());
        outs.write_all(id, learn::table_source(&cmd, &learned.locals).as_bytes())?;
        let cmd = format!(
            "tractus learn --acoustic-out {}",
            args.acoustic_out.display()
        );
        outs.write_all(
            acoustic,
            learn::formant_table_source(&cmd, &learned.formant_locals).as_bytes(),
        )?;
        outs.commit()?;
        writeln!(
            out,
            "learned {} centres ({} with formants) in {:.1} s; wrote {} and {}",
            learned.locals.len(),
            learned.formant_locals.len(),
            start.elapsed().as_secs_f64(),
            args.out.display(),
            args.acoustic_out.display()
        )
        .map_err(stdout_error)?;
        return Ok(());
    }
    match learn::compare(&learned) {
        Ok(()) => writeln!(
            out,
            "checked {} centres in {:.1} s: the compiled-in tables are what learning gives",
            learned.locals.len(),
            start.elapsed().as_secs_f64()
        )
        .map_err(stdout_error),
        Err(why) => Err(Error::Unmet(format!(
            "a compiled-in forward model is stale ({why}): re-run `tractus learn`"
        ))),
    }
}
