"""A recording's content, read back for comparison: every entity's rows of every column."""

from rerun.chunk import RrdReader

#: The columns that differ between any two recordings of a run: the row ids, the time it was written.
_PER_WRITE = ("rerun.controls.RowId", "RecordingInfo:start_time")


def content(path):
    """(entity, column) -> (times ns (n,), values (n,) as Python objects) of the recording at
    ``path``, rows ordered by time then value (static rows at time -1), from every chunk."""
    rows = {}
    for chunk in RrdReader(path).stream().to_chunks():
        batch = chunk.to_record_batch()
        times = (batch.column("sim_time").cast("int64").to_pylist() if "sim_time" in batch.schema.names
                 else [-1] * chunk.num_rows)
        for column in batch.schema.names:
            if column == "sim_time" or column in _PER_WRITE:
                continue
            values = batch.column(column).to_pylist()
            rows.setdefault((chunk.entity_path, column), []).extend(
                (t, repr(v)) for t, v in zip(times, values) if v is not None)
    return {key: sorted(pairs) for key, pairs in rows.items()}
