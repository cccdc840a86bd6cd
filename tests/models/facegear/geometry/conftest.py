"""What the geometry tests share: the face gear's parameter file and the TCA of its two drives
(computed once for the package)."""

import pytest

from modelgen.models.facegear.geometry.radial_limits import checked_design
from modelgen.models.facegear.geometry.tca import tooth_contact_analysis
from modelgen.models.facegear.parameter_file import load_parameters


@pytest.fixture(scope="package")
def values():
    return dict(load_parameters().values)


@pytest.fixture(scope="package")
def modified(values):
    return tooth_contact_analysis(checked_design(values, modified=True))


@pytest.fixture(scope="package")
def standard(values):
    return tooth_contact_analysis(checked_design(values, modified=False), samples=31)
