# Settings of `jupyter nbconvert --config nbconvert_config.py ... --execute --inplace`, the
# command that re-executes a chapter (README.md, "Editing and re-running a chapter"): an
# unchanged chapter, re-executed, is unchanged apart from outputs that really change.
c = get_config()  # noqa: F821 (provided by traitlets when the file is loaded)

# No per-cell execution timestamps in the cell metadata.
c.ExecutePreprocessor.record_timing = False
# The longest chapter takes under a minute; this only stops a hung kernel.
c.ExecutePreprocessor.timeout = 600
c.ExecutePreprocessor.kernel_name = "python3"
# A cell's consecutive stdout (stderr) chunks become one output, however the kernel happened
# to flush them: otherwise the same prints are stored split at different places on every run.
c.Exporter.preprocessors = ["nbconvert.preprocessors.CoalesceStreamsPreprocessor"]
