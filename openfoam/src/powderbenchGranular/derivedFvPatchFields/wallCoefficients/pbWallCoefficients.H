/*---------------------------------------------------------------------------*\
    powderbench: checked reading of the scalar coefficients of a wall
    boundary condition (pbJohnsonJacksonParticleSlip,
    pbVibratingWallParticleTheta).

Description
    readWallCoefficient(dict, keyword, patch, fieldName, lower, lowerIncluded,
    upper) returns dict's plain scalar `keyword`; missing, or outside
    [lower, upper] ((lower, upper] with lowerIncluded = false; upper = GREAT:
    no upper limit), it is a FatalIOError at construction naming the keyword,
    the patch, the field and the value (openfoam/README.md).

Usage
    readWallCoefficient(dict, "specularityCoefficient", p, iF.name(),
                        0, false, 1)       // (0, 1]

\*---------------------------------------------------------------------------*/

#ifndef pbWallCoefficients_H
#define pbWallCoefficients_H

#include "dictionary.H"
#include "fvPatch.H"
#include "IOstreams.H"

namespace Foam
{

inline scalar readWallCoefficient
(
    const dictionary& dict,
    const word& keyword,
    const fvPatch& patch,
    const word& fieldName,
    const scalar lower,
    const bool lowerIncluded,
    const scalar upper
)
{
    if (!dict.found(keyword, keyType::LITERAL))
    {
        FatalIOErrorInFunction(dict)
            << "Keyword '" << keyword << "' missing for patch "
            << patch.name() << " of field " << fieldName
            << " (entry '" << keyword << "' not found in "
            << dict.name() << ")" << exit(FatalIOError);
    }

    const scalar value = dict.get<scalar>(keyword, keyType::LITERAL);

    const bool belowLower = lowerIncluded ? (value < lower) : (value <= lower);

    if (belowLower || value > upper)
    {
        FatalIOErrorInFunction(dict)
            << "Keyword '" << keyword << "' on patch " << patch.name()
            << " of field " << fieldName << " has value " << value
            << ", outside the allowed range "
            << (lowerIncluded ? "[" : "(") << lower << ", ";

        if (upper < GREAT)
        {
            FatalIOError << upper << "]";
        }
        else
        {
            FatalIOError << "inf)";
        }

        FatalIOError << exit(FatalIOError);
    }

    return value;
}

} // End namespace Foam

#endif
