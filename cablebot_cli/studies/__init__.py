"""Studies: sweeps and Monte Carlo over any scenario field, run on Dask (the top floor of the package).

* `description` — the sweep file (pydantic) and its expansion into validated points;
* `description_files` — reading a sweep, tune or map file as a scenario is read (hostile YAML refused,
  errors by line and field);
* `executor` — tasks (one kernel call each) and the Dask client (LocalCluster or an existing cluster);
* `sweep` — orchestration: pending points, streaming to disk, resume;
* `study_file` — the study HDF5 table, its CSV, and `read_study`;
* `figures` — pictures of a study file.

It calls the same library functions as `cablebot simulate` and `cablebot dlcc` and adds no physics.
"""
