# Lab 2: your answers. Replace each ~ (YAML's "nothing") with your answer, then
#   vantage lab check 2 --dir .
# Numbers come from your own sweep (results/lab2): the report's table (report/summary.md or
# report.html) and the runs' files (results/lab2/runs/<run>/iterations.csv, view.html).
gaussian:
  unknown_cells_final: ~   # mean over the 3 seeds of the unknown target cells after the last view
entropy:
  unknown_cells_final: ~
fewer_unknown: ~           # gaussian or entropy: which leaves fewer unknown cells (on the mean)?
first_differing_view: ~    # at seed 1: the first iteration (iterations.csv counts from 0) whose chosen view (x, y, z) differs between the two
why_same_first_view: ~     # a few sentences: why do the two choose the same first view?
why_different_later: ~     # a few sentences: what makes them differ after it? (use Eq. 1 and 2 of the page)
