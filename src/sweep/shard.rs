//! `--shard I/N`: the I-th (1-based) of N interleaved slices of a sweep's runs, for array jobs;
//! `--shard auto` takes I and N from the Slurm array task the process runs in, so the task
//! count is written once, in `#SBATCH --array`.

use std::str::FromStr;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1..=count.
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// Whether the run with this index belongs to the shard: runs are dealt round-robin, so
    /// every shard gets a similar mix of grid points.
    pub fn contains(&self, run_index: usize) -> bool {
        run_index % self.count == self.index - 1
    }

    /// The shard of the Slurm array task described by `var` (the environment, in use): task
    /// `SLURM_ARRAY_TASK_ID` of the range `SLURM_ARRAY_TASK_MIN..=MAX` in steps of
    /// `SLURM_ARRAY_TASK_STEP`, `SLURM_ARRAY_TASK_COUNT` tasks in all. Any range works
    /// (`0-7`, `1-8`, `10-24:2`, with or without a `%` limit); a list of ids that is not a
    /// range would leave runs to no task, and is refused.
    pub fn from_slurm(var: impl Fn(&str) -> Option<String>) -> Result<Self, String> {
        let number = |name: &str| -> Result<Option<u64>, String> {
            match var(name) {
                None => Ok(None),
                Some(v) => v
                    .trim()
                    .parse()
                    .map(Some)
                    .map_err(|_| format!("--shard auto: {name} = `{v}` is not a whole number")),
            }
        };
        let required = |name: &str| -> Result<u64, String> {
            number(name)?.ok_or_else(|| {
                format!("--shard auto needs a Slurm array task, but {name} is not set (submit with sbatch --array, or give --shard I/N)")
            })
        };
        let id = required("SLURM_ARRAY_TASK_ID")?;
        let count = required("SLURM_ARRAY_TASK_COUNT")?;
        let min = required("SLURM_ARRAY_TASK_MIN")?;
        let max = required("SLURM_ARRAY_TASK_MAX")?;
        let step = number("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1);
        if step == 0 || count == 0 || max < min || id < min || id > max {
            return Err(format!("--shard auto: inconsistent Slurm array (task {id} of {count}, ids {min}–{max} in steps of {step})"));
        }
        if (max - min) / step + 1 != count || (max - min) % step != 0 {
            return Err(format!(
                "--shard auto: the array's ids are not one range ({count} tasks, ids {min}–{max} in steps of {step}); submit a range such as --array=1-{count}"
            ));
        }
        if (id - min) % step != 0 {
            return Err(format!(
                "--shard auto: task id {id} is not on the array's range {min}–{max}:{step}"
            ));
        }
        Ok(Shard {
            index: ((id - min) / step + 1) as usize,
            count: count as usize,
        })
    }
}

impl FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad =
            || format!("`{s}` is not a shard: expected I/N with 1 ≤ I ≤ N, e.g. 3/8, or auto");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

/// What `--shard` says: a slice given by hand, or the Slurm array task's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShardChoice {
    Given(Shard),
    Auto,
}

impl FromStr for ShardChoice {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if s.trim() == "auto" {
            Ok(ShardChoice::Auto)
        } else {
            s.parse().map(ShardChoice::Given)
        }
    }
}

impl ShardChoice {
    /// The shard to run, with `var` the environment. A hand-given count that disagrees with
    /// the Slurm array the process runs in is an error: runs would be left to no task.
    pub fn resolve(self, var: impl Fn(&str) -> Option<String>) -> Result<Shard, String> {
        match self {
            ShardChoice::Auto => Shard::from_slurm(var),
            ShardChoice::Given(shard) => {
                if let Some(tasks) =
                    var("SLURM_ARRAY_TASK_COUNT").and_then(|c| c.trim().parse::<usize>().ok())
                {
                    if tasks != shard.count {
                        return Err(format!(
                            "--shard {}/{} disagrees with this Slurm array of {tasks} tasks: runs of the other shards would never run; use --shard auto",
                            shard.index, shard.count
                        ));
                    }
                }
                Ok(shard)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env<'a>(pairs: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |k| {
            pairs
                .iter()
                .find(|(n, _)| *n == k)
                .map(|(_, v)| v.to_string())
        }
    }

    fn array(
        id: &str,
        min: &str,
        max: &str,
        count: &str,
        step: &str,
    ) -> Vec<(&'static str, String)> {
        vec![
            ("SLURM_ARRAY_TASK_ID", id.into()),
            ("SLURM_ARRAY_TASK_MIN", min.into()),
            ("SLURM_ARRAY_TASK_MAX", max.into()),
            ("SLURM_ARRAY_TASK_COUNT", count.into()),
            ("SLURM_ARRAY_TASK_STEP", step.into()),
        ]
    }

    fn auto(vars: &[(&'static str, String)]) -> Result<Shard, String> {
        let pairs: Vec<(&str, &str)> = vars.iter().map(|(k, v)| (*k, v.as_str())).collect();
        ShardChoice::Auto.resolve(env(&pairs))
    }

    #[test]
    fn auto_reads_one_and_zero_based_and_stepped_ranges() {
        let s = |index, count| Ok(Shard { index, count });
        assert_eq!(auto(&array("1", "1", "8", "8", "1")), s(1, 8));
        assert_eq!(auto(&array("8", "1", "8", "8", "1")), s(8, 8));
        assert_eq!(auto(&array("0", "0", "7", "8", "1")), s(1, 8));
        assert_eq!(auto(&array("7", "0", "7", "8", "1")), s(8, 8));
        assert_eq!(auto(&array("14", "10", "24", "8", "2")), s(3, 8));
        let mut no_step = array("3", "1", "4", "4", "1");
        no_step.pop();
        assert_eq!(auto(&no_step), s(3, 4));
    }

    #[test]
    fn auto_refuses_what_would_leave_runs_to_no_task() {
        // --array=1,3,7: three tasks whose ids are not a range.
        let e = auto(&array("3", "1", "7", "3", "1")).unwrap_err();
        assert!(e.contains("not one range"), "{e}");
        let e = auto(&[]).unwrap_err();
        assert!(e.contains("SLURM_ARRAY_TASK_ID is not set"), "{e}");
        let e = auto(&array("x", "1", "8", "8", "1")).unwrap_err();
        assert!(e.contains("`x` is not a whole number"), "{e}");
        let e = auto(&array("9", "1", "8", "8", "1")).unwrap_err();
        assert!(e.contains("inconsistent"), "{e}");
    }

    #[test]
    fn a_given_count_must_match_the_array() {
        let vars = array("2", "1", "8", "8", "1");
        let pairs: Vec<(&str, &str)> = vars.iter().map(|(k, v)| (*k, v.as_str())).collect();
        let given = |s: &str| s.parse::<ShardChoice>().unwrap().resolve(env(&pairs));
        assert_eq!(given("2/8"), Ok(Shard { index: 2, count: 8 }));
        assert!(given("2/16")
            .unwrap_err()
            .contains("disagrees with this Slurm array of 8"));
        // Outside Slurm a given shard is taken as it is.
        assert_eq!(
            "2/16".parse::<ShardChoice>().unwrap().resolve(|_| None),
            Ok(Shard {
                index: 2,
                count: 16
            })
        );
        assert!("auto/8".parse::<ShardChoice>().is_err());
    }
}
