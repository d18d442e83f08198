//! The process's page-fault count, shared by the benches and the tests that
//! count what a refinement or a frame faults in (`#[path]`-included).

/// The minor page faults of this process so far (`/proc/self/stat`, field
/// 10); `None` where that cannot be read.
pub fn minor_faults() -> Option<u64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = stat.get(stat.rfind(')')? + 2..)?;
    rest.split(' ').nth(7)?.parse().ok()
}
