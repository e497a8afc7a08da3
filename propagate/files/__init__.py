"""Files: crash-safe HDF5 histories (:mod:`~propagate.files.history`), the shadow-copy
transactions behind them (:mod:`~propagate.files.shadowfile`), the single-writer lock
(:mod:`~propagate.files.locking`), what a failed write is (:mod:`~propagate.files.writefailure`)
and writers that fan one run out to several sinks
(:mod:`~propagate.files.tee`).  I/O only reads and writes; it knows no driver."""
