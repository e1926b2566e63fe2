"""The keypoint noise's Fisher information used by the height bound (`height_bound.Noise`)."""

from __future__ import annotations

import numpy as np
from scipy import integrate, stats

from keypoints.synthetic.height_bound import Noise


def _numeric_information(nu: float, sd: float) -> float:
    """∫ (∂ log p / ∂μ)² p of a Student t scaled to SD ``sd``, by quadrature (1/m²)."""
    scale = sd * np.sqrt((nu - 2) / nu)

    def integrand(x: float) -> float:
        score = (nu + 1) * x / (nu * scale**2 + x**2)
        return float(score**2 * stats.t.pdf(x, nu, scale=scale))

    return float(integrate.quad(integrand, -np.inf, np.inf)[0])


def test_kp_height_bound_information_student_t() -> None:
    """t₃ at SD 8 mm: 2 / σ² (twice a Gaussian's), as the score's quadrature gives (1e-6)."""
    noise = Noise(sd_m=0.008, foot_factor=1.5, tail_dof=3.0)
    assert np.isclose(noise.information("ankle"), 2.0 / 0.008**2, rtol=1e-12)
    assert np.isclose(noise.information("ankle"), _numeric_information(3.0, 0.008), rtol=1e-6)
    assert np.isclose(noise.information("heel"), 2.0 / 0.012**2, rtol=1e-12)
    assert np.isclose(Noise(0.008, 1.5, 7.0).information("hip"),
                      _numeric_information(7.0, 0.008), rtol=1e-6)


def test_kp_height_bound_information_gaussian() -> None:
    """Gaussian noise: 1 / σ², the foot points' SD ``foot_factor`` × the ankle's."""
    noise = Noise(sd_m=0.004, foot_factor=2.0, tail_dof=None)
    assert np.isclose(noise.information("ankle"), 1.0 / 0.004**2, rtol=1e-12)
    assert np.isclose(noise.information("small_toe"), 1.0 / 0.008**2, rtol=1e-12)
