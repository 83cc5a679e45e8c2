//! The checkpoint format's version, and the version being decoded or encoded (the one thing a
//! type's layout may depend on). Apart from `checkpoint.rs`, which imports `World`, so that the
//! types a `World` holds can ask without importing it.

/// Bump when the serialized state changes shape.
pub const CHECKPOINT_VERSION: u32 = 3;
/// The oldest version this build reads: version 2 differs only in the SQ warm starts, which had
/// no step before (none on load: the first step predicts its start
/// the first-step way, so saved beds stay comparable across builds).
pub const OLDEST_READABLE: u32 = 2;

/// Why this build cannot read or write format `version` (`verb`: "reads" or "writes"), if it
/// cannot.
pub(crate) fn unsupported(version: u32, verb: &str) -> Option<String> {
    (!(OLDEST_READABLE..=CHECKPOINT_VERSION).contains(&version)).then(|| {
        format!(
            "format version {version}: this build {verb} {OLDEST_READABLE} to {CHECKPOINT_VERSION}"
        )
    })
}

thread_local! {
    /// The version of the checkpoint this thread is decoding or encoding, for the one type
    /// whose layout depends on it (`HistoryStore`'s warm starts).
    static DECODING: std::cell::Cell<u32> = const { std::cell::Cell::new(CHECKPOINT_VERSION) };
    static ENCODING: std::cell::Cell<u32> = const { std::cell::Cell::new(CHECKPOINT_VERSION) };
}

/// The format version being decoded on this thread (the current one outside a load).
pub(crate) fn decoding_version() -> u32 {
    DECODING.with(|d| d.get())
}

/// The format version being encoded on this thread (the current one outside a save).
pub(crate) fn encoding_version() -> u32 {
    ENCODING.with(|d| d.get())
}

/// Runs `decode` with [`decoding_version`] answering `version`.
pub(crate) fn decoding_as<T>(version: u32, decode: impl FnOnce() -> T) -> T {
    with_version(&DECODING, version, decode)
}

/// Runs `encode` with [`encoding_version`] answering `version`.
pub(crate) fn encoding_as<T>(version: u32, encode: impl FnOnce() -> T) -> T {
    with_version(&ENCODING, version, encode)
}

type Slot = std::thread::LocalKey<std::cell::Cell<u32>>;

/// Sets `slot` to `version` for `run`, and back to what it was after, also when `run` panics.
fn with_version<T>(slot: &'static Slot, version: u32, run: impl FnOnce() -> T) -> T {
    struct Restore(&'static Slot, u32);
    impl Drop for Restore {
        fn drop(&mut self) {
            let before = self.1;
            self.0.with(|d| d.set(before));
        }
    }
    let _restore = Restore(slot, slot.with(|d| d.replace(version)));
    run()
}
