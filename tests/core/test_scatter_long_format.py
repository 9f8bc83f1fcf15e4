"""Scatter diagrams in the long format (hs_m, tp_s, probability[, heading_deg])."""
import numpy as np
import pytest

from offshore_ocp.operability.scatter import read_long_format, read_metocean_stats, read_scatter, workability


def write(tmp_path, text, name="long.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_rows_become_cells_with_hs_as_the_upper_edge(tmp_path):
    path = write(tmp_path, "hs_m,tp_s,probability,heading_deg\n"
                           "1.0,6,0.10,180\n1.0,6,0.05,90\n2.0,6,0.20,180\n1.0,9,0.25,180\n3.0,9,0.40,0\n")
    d = read_long_format(path)
    np.testing.assert_array_equal(d.hs_edges_m, [0.0, 1.0, 2.0, 3.0])
    np.testing.assert_array_equal(d.tp_centres_s, [6.0, 9.0])
    np.testing.assert_allclose(d.tp_edges_s, [4.5, 7.5, 10.5])
    # the two headings of (1 m, 6 s) add up; the operation picks its own relative heading
    np.testing.assert_allclose(d.probability, [[0.15, 0.25], [0.20, 0.0], [0.0, 0.40]], rtol=0, atol=1e-15)
    assert d.total == pytest.approx(1.0)
    # a limit of 2 m at both periods: every cell but the 3 m one
    assert workability(d, [6, 9], [2.0, 2.0]) == pytest.approx(0.60, rel=1e-12)
    # 2 m at 6 s, 1 m at 9 s
    assert workability(d, [6, 9], [2.0, 1.0]) == pytest.approx(0.60, rel=1e-12)
    assert workability(d, [6, 9], [1.0, 1.0]) == pytest.approx(0.40, rel=1e-12)


def test_either_format_is_told_by_its_first_cell(tmp_path):
    shipped = read_scatter(None)
    np.testing.assert_array_equal(shipped.probability, read_metocean_stats().probability)
    long = write(tmp_path, "tp_s,hs_m,probability\n8,1.5,1.0\n")
    assert read_scatter(long).probability.tolist() == [[1.0]]


@pytest.mark.parametrize("text, reason", [
    ("hs,tp,p\n1,2,0.5\n", "needs the columns"),
    ("hs_m,tp_s,probability\n1,x,0.5\n", "a number"),
    ("hs_m,tp_s,probability\n1,8,-0.5\n", "probabilities >= 0"),
    ("hs_m,tp_s,probability\n1,8,nan\n", "finite"),
    ("hs_m,tp_s,probability\n1,8,0.7\n2,8,0.7\n", "above 1"),
    ("hs_m,tp_s,probability\n", "some rows"),
])
def test_a_bad_long_table_is_refused_in_one_line(tmp_path, text, reason):
    with pytest.raises(ValueError) as err:
        read_scatter(write(tmp_path, text))
    assert reason in str(err.value) and "\n" not in str(err.value)
