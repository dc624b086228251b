//! Shards: `I/N`, and `auto` from Slurm's or Kubernetes' variables.

use dataset::Shard;
use std::collections::HashMap;

fn parse(arg: &str, vars: &[(&str, &str)]) -> Result<Shard, String> {
    let env: HashMap<String, String> = vars
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    Shard::parse(arg, &|name| env.get(name).cloned()).map_err(|e| e.to_string())
}

#[test]
fn explicit_shards_count_from_zero() {
    assert_eq!(parse("2/3", &[]), Ok(Shard { index: 2, count: 3 }));
    let err = parse("3/3", &[]).unwrap_err();
    assert!(err.contains("shard 3 does not exist among 3"), "{err}");
    for bad in ["1", "a/3", "1/0", "-1/3"] {
        assert!(parse(bad, &[]).is_err(), "{bad}");
    }
    let s = Shard { index: 1, count: 3 };
    assert_eq!((0..7).filter(|p| s.owns(*p)).collect::<Vec<_>>(), [1, 4]);
    assert_eq!(s.trajectories_file(), "trajectories-shard-1-of-3.parquet");
    assert_eq!(Shard::WHOLE.trajectories_file(), "trajectories.parquet");
}

#[test]
fn auto_reads_a_slurm_array_task() {
    let task = [
        ("SLURM_ARRAY_TASK_ID", "5"),
        ("SLURM_ARRAY_TASK_MIN", "4"),
        ("SLURM_ARRAY_TASK_MAX", "7"),
        ("SLURM_ARRAY_TASK_COUNT", "4"),
    ];
    assert_eq!(parse("auto", &task), Ok(Shard { index: 1, count: 4 }));
    assert_eq!(parse("auto/4", &task), Ok(Shard { index: 1, count: 4 }));
    assert!(parse("auto/5", &task)
        .unwrap_err()
        .contains("has 4 tasks, not 5"));
    let stepped = [
        ("SLURM_ARRAY_TASK_ID", "2"),
        ("SLURM_ARRAY_TASK_MIN", "0"),
        ("SLURM_ARRAY_TASK_MAX", "6"),
        ("SLURM_ARRAY_TASK_COUNT", "4"),
        ("SLURM_ARRAY_TASK_STEP", "2"),
    ];
    assert!(parse("auto", &stepped)
        .unwrap_err()
        .contains("one range of consecutive indices"));
}

#[test]
fn auto_over_n_reads_a_kubernetes_indexed_job() {
    let pod = [("JOB_COMPLETION_INDEX", "7")];
    assert_eq!(parse("auto/8", &pod), Ok(Shard { index: 7, count: 8 }));
    assert!(parse("auto", &pod).unwrap_err().contains("use `auto/N`"));
    assert!(parse("auto/7", &pod)
        .unwrap_err()
        .contains("shard 7 does not exist among 7"));
    assert!(parse("auto", &[]).unwrap_err().contains("neither Slurm"));
}
