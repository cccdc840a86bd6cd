"""The arm series of eq 36: the reference parameter file's is the fit to the TCA's arm."""

import numpy as np

from modelgen.models.facegear.geometry.arm import fit_arm


def test_reference_arm_series_is_the_tca_fit(values, modified):
    fit = fit_arm(modified, values["contact_ratio"], values["arm_harmonics"])
    assert np.allclose(
        np.array(values["arm_harmonic_amplitudes"]) * 1e3, fit.series.sin, rtol=1e-5, atol=1e-6
    )
    assert np.allclose(
        np.array(values["arm_harmonic_cos_amplitudes"]) * 1e3, fit.series.cos, rtol=1e-5, atol=1e-6
    )
    # the arm jumps at the transfer to the next pair, so a 5-term series is off there (Gibbs)
    assert fit.rms_error < 0.015 and fit.max_error < 0.07
