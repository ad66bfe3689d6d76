/**
 * @class vtkAFAlgorithm
 * @brief The base of AngioFusion's algorithms whose ports mix data types (tables, point sets and
 * images), which VTK's typed algorithm bases (vtkImageAlgorithm, vtkPolyDataAlgorithm) do not
 * serve.
 *
 * It routes the pipeline's requests to three overridable steps, as VTK's typed bases do:
 * RequestInformation (announce the geometry the outputs will have), RequestUpdateExtent (ask the
 * inputs for what RequestData needs) and RequestData. Each returns 1 on success and, by default,
 * does nothing. On ParaView's pieces (MPI ranks) they run for the first piece only: the others
 * hold empty outputs (see vtkAFPieces.h). No exception leaves ProcessRequest: an allocation that
 * fails (std::bad_alloc) or any other std::exception becomes an error and empty outputs
 * (afvtk::GuardRequest).
 *
 * @sa vtkAFCommon.h for the error sentence every AngioFusion message uses (vtkAFErrorMacro).
 */
#ifndef vtkAFAlgorithm_h
#define vtkAFAlgorithm_h

#include "AngioFusionCommonModule.h"

#include <vtkAlgorithm.h>

class ANGIOFUSIONCOMMON_EXPORT vtkAFAlgorithm : public vtkAlgorithm
{
public:
  vtkTypeMacro(vtkAFAlgorithm, vtkAlgorithm);

  vtkTypeBool ProcessRequest(vtkInformation* request, vtkInformationVector** inputs,
                             vtkInformationVector* outputs) override;

protected:
  vtkAFAlgorithm() = default;
  ~vtkAFAlgorithm() override = default;

  virtual int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*)
  {
    return 1;
  }
  virtual int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*)
  {
    return 1;
  }
  virtual int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*)
  {
    return 1;
  }

private:
  int Dispatch(vtkInformation* request, vtkInformationVector** inputs,
               vtkInformationVector* outputs);

  vtkAFAlgorithm(const vtkAFAlgorithm&) = delete;
  void operator=(const vtkAFAlgorithm&) = delete;
};

#endif
