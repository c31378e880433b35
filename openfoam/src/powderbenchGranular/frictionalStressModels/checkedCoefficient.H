/*---------------------------------------------------------------------------*\
    powderbench: reading sub-model coefficients with a clear failure.

Description
    readCheckedCoefficient(dict, key, model, positive) returns the scalar
    `key` of `dict`; a missing, negative or (positive = true) zero value is a
    FatalIOError at start-up naming the keyword, the model and the value.
    Used by the frictional stress and cohesion models (openfoam/README.md).

Usage
    C0_ = powderbench::readCheckedCoefficient(coeffDict_, "C0", typeName);

\*---------------------------------------------------------------------------*/

#ifndef powderbenchCheckedCoefficient_H
#define powderbenchCheckedCoefficient_H

#include "dictionary.H"
#include "error.H"

namespace Foam
{
namespace powderbench
{

inline scalar readCheckedCoefficient
(
    const dictionary& dict,
    const word& key,
    const word& modelName,
    const bool positive = false
)
{
    if (!dict.found(key, keyType::LITERAL))
    {
        FatalIOErrorInFunction(dict)
            << modelName << ": coefficient '" << key << "' is missing in "
            << dict.name() << exit(FatalIOError);
    }

    const scalar value = dict.get<scalar>(key);

    if (value < 0 || (positive && value == 0))
    {
        FatalIOErrorInFunction(dict)
            << modelName << ": coefficient '" << key << "' = " << value
            << " in " << dict.name() << " must be "
            << (positive ? "> 0" : ">= 0") << exit(FatalIOError);
    }

    return value;
}

} // End namespace powderbench
} // End namespace Foam

#endif
