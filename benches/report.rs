//! Speed targets of issues 5 and 9: the README's main-job command, `torvib report --out DIR` for the bundled
//! reference drive train (modes, Campbell, margin, forced response, the coupling rig at 10 frequencies with
//! hysteresis loops, ice cases 1–4 with the hydraulic and the linear coupling and the linear frequency-domain
//! answers, the plots and the HTML page) — target 30 s (issue 5), 10 s (issue 9) in release on 2 cores. The whole process is timed, as a
//! user meets it.

use criterion::{Criterion, criterion_group, criterion_main};
use std::process::Command;

fn report_command(c: &mut Criterion) {
    let exe = env!("CARGO_BIN_EXE_torvib");
    let dir = std::env::temp_dir().join(format!("torvib-bench-report-{}", std::process::id()));
    let mut g = c.benchmark_group("report");
    g.sample_size(10);
    g.measurement_time(std::time::Duration::from_secs(30));
    g.bench_function("reference_drive_train_main_job", |b| {
        b.iter(|| {
            let out =
                Command::new(exe).args(["report", "--quiet", "--out"]).arg(&dir).output().expect("run torvib report");
            assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        })
    });
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, report_command);
criterion_main!(benches);
