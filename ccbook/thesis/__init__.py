"""What the thesis printed: numbers (matrices, gains, bounds) and printed forms of its LMIs.

The one home of printed material, one module per chapter: ``ch3`` (section 3.4), ``ch4``
(section 4.4) and ``_lemma6`` (the printed (38a), (38b)), ``ch5`` (section 5.4, with the printed
(70a) readings and (79)). Plain read-only data and printed-form builders; methods and cases import
it, it imports neither (a layer contract).
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
