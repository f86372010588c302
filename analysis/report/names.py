"""The report's names of the model's laws and parameters, shared by its sections (from the
model vocabulary, analysis.physics.catalogue)."""
from analysis.physics import catalogue


def _sentence_case(text):
    return text[:1].upper() + text[1:]


def law_name(law):
    """A law's display name at the start of a sentence."""
    return _sentence_case(catalogue.LAW_DISPLAY_NAME.get(law, law))


def symbol(parameter_name):
    """A law parameter's symbol (γ, k), else its key."""
    return catalogue.PARAMETER_SYMBOL.get(parameter_name, parameter_name)
