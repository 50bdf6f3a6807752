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


from nbconvert.preprocessors import Preprocessor  # noqa: E402


class DropFigureRepr(Preprocessor):
    """Store a figure as its image only.

    Matplotlib's inline backend sends, beside the PNG, the text ``<Figure size 680x400 with 1
    Axes>``; it says nothing about the figure and would show wherever the image is not
    rendered. ``tests/test_notebook_sources.py`` checks that no chapter stores one.
    """

    def preprocess_cell(self, cell, resources, index):
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if any(k.startswith("image/") for k in data) and \
                    str(data.get("text/plain", "")).startswith("<Figure"):
                del data["text/plain"]
        return cell, resources


c.Exporter.preprocessors = ["nbconvert.preprocessors.CoalesceStreamsPreprocessor", DropFigureRepr]
