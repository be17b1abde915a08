//! Wall-clock time as text, for names and notes (never for anything a trajectory depends on).

/// `YYYYmmdd-HHMMSS` in UTC, from the system clock.
pub fn utc_stamp() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs() as i64);
    stamp_of(secs)
}

/// `YYYYmmdd-HHMMSS.mmm` in UTC, from the system clock: [`utc_stamp`] to the millisecond.
pub fn utc_stamp_millis() -> String {
    let ms = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_millis() as i64);
    stamp_millis_of(ms)
}

/// `YYYYmmdd-HHMMSS.mmm` of `ms` milliseconds after the Unix epoch, in UTC.
pub fn stamp_millis_of(ms: i64) -> String {
    format!(
        "{}.{:03}",
        stamp_of(ms.div_euclid(1000)),
        ms.rem_euclid(1000)
    )
}

/// `YYYYmmdd-HHMMSS` of `secs` seconds after the Unix epoch, in UTC.
pub fn stamp_of(secs: i64) -> String {
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil-from-days (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}{m:02}{d:02}-{:02}{:02}{:02}",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    #[test]
    fn known_dates() {
        assert_eq!(super::stamp_of(0), "19700101-000000");
        assert_eq!(super::stamp_of(951_782_400), "20000229-000000");
        assert_eq!(super::stamp_of(1_797_379_199), "20261215-235959");
        assert_eq!(
            super::stamp_millis_of(1_797_379_199_007),
            "20261215-235959.007"
        );
    }
}
